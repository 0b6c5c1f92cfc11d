#pragma once
// evdev backend (libevdev): absolute axes and keys of /dev/input/event*,
// found by identity (VID:PID:serial, name), with event times switched to
// CLOCK_MONOTONIC (EVIOCSCLOCKID), the kernel's fuzz and flat cleared on
// the bound axes (EVIOCSABS) so the full resolution arrives, an optional
// exclusive grab, and SYN_DROPPED handled by libevdev's resync.
#include <string>

#include "hal/inceptors/evdev_decoder.hpp"
#include "hal/inceptors/inceptor_source.hpp"

struct libevdev;

namespace hsim::hal {

std::string evdev_code_name(std::uint16_t type, std::uint32_t code);

struct EvdevNodeInfo {
  std::string path;
  std::string name;
  std::string uniq;
  std::uint16_t vendor = 0, product = 0, bustype = 0;
  int abs_axes = 0;
  int keys = 0;
};
// The event nodes of this machine (for `hsim calibrate` and diagnostics).
std::vector<EvdevNodeInfo> list_evdev_nodes(const std::string& dir = "/dev/input");

class EvdevSource final : public InceptorSource {
 public:
  explicit EvdevSource(const DeviceSpec& spec, std::string dir = "/dev/input");
  ~EvdevSource() override;
  int fd() const noexcept override { return fd_; }
  PollStatus poll(SourceOutput& out, rt::Nanos now) noexcept override;
  bool reopen() override;
  std::string describe() const override;
  const std::string& path() const noexcept { return path_; }
  bool clock_monotonic() const noexcept { return clock_monotonic_; }
  static constexpr int kMaxEventsPerPoll = 1024;

 private:
  bool open_matching();
  void close_device() noexcept;
  DeviceSpec spec_;
  std::string dir_;
  EvdevDecoder decoder_;
  libevdev* dev_ = nullptr;
  int fd_ = -1;
  std::string path_;
  std::string found_;
  bool clock_monotonic_ = false;
  bool grabbed_ = false;
  bool seeded_ = false;
};

}  // namespace hsim::hal
