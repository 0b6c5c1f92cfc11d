#pragma once
// SocketCAN backend: a CAN_RAW socket on one interface, kernel filters for
// the identifiers the rig binds, classic and FD frames, error frames
// (controller state: warning, passive, bus-off, restarted), kernel receive
// timestamps (SO_TIMESTAMPING software, else SO_TIMESTAMPNS) converted to
// CLOCK_MONOTONIC, and the kernel's drop counter (SO_RXQ_OVFL).
#include <string>

#include "hal/inceptors/can_decoder.hpp"
#include "hal/inceptors/inceptor_source.hpp"

namespace hsim::hal {

class CanSocketSource final : public InceptorSource {
 public:
  explicit CanSocketSource(const DeviceSpec& spec);
  ~CanSocketSource() override;
  int fd() const noexcept override { return fd_; }
  PollStatus poll(SourceOutput& out, rt::Nanos now) noexcept override;
  bool reopen() override;
  std::string describe() const override;
  const CanDeviceDecoder& decoder() const noexcept { return decoder_; }
  // Frames read per poll at most, so that a flood cannot hold the I/O thread.
  static constexpr int kMaxFramesPerPoll = 512;

 private:
  bool open_socket();
  void close_socket() noexcept;
  DeviceSpec spec_;
  CanDeviceDecoder decoder_;
  int fd_ = -1;
  std::uint32_t last_drops_ = 0;
  bool timestamping_ = false;
  std::string error_;
};

}  // namespace hsim::hal
