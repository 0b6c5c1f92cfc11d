#pragma once
// Sources that run on time alone: scripted inputs (tests, the automatic
// pilot, hands-off runs), an external source fed by another thread, and the
// replays of recorded CAN and evdev streams. On the virtual clock they give
// the same samples at the same ticks every run.
#include <cmath>
#include <cstdint>
#include <iosfwd>
#include <limits>
#include <string>
#include <vector>

#include "hal/inceptors/can_decoder.hpp"
#include "hal/inceptors/evdev_decoder.hpp"
#include "hal/inceptors/inceptor_source.hpp"
#include "rt/latest.hpp"

namespace hsim::hal {

// One keyframe: at t_s (from the start of the script) the axes take these
// values (NaN = keep the current one); `ramp` interpolates linearly from the
// previous keyframe, else the value steps at t_s.
struct Keyframe {
  double t_s = 0.0;
  std::array<double, kAxisCount> axes{
      std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN(),
      std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()};
  std::uint64_t buttons = 0;
  bool ramp = false;
};

// Script text, one keyframe per line ('#' starts a comment):
//   t_s  cyclic_x  cyclic_y  collective  pedals  [buttons]  [step|ramp]
// a value '-' keeps the current one; buttons are names joined by '+'
// (trim_release+afcs_engage) or '-' for none. Throws std::runtime_error
// ("file:line: what").
std::vector<Keyframe> parse_script(std::istream& in, const std::string& file_name);

class ScriptedSource final : public InceptorSource {
 public:
  // `initial`: the values before the first keyframe (centred cyclic and pedals,
  // collective at `initial_collective`).
  ScriptedSource(const DeviceSpec& spec, std::vector<Keyframe> frames, double initial_collective = 0.5);
  int fd() const noexcept override { return -1; }
  PollStatus poll(SourceOutput& out, rt::Nanos now) noexcept override;
  rt::Nanos next_event_ns() const noexcept override;
  bool connected() const noexcept override { return true; }
  std::string describe() const override;
  // The values the script gives at t_s from its start.
  void evaluate(double t_s, std::array<double, kAxisCount>& axes, std::uint64_t& buttons) const noexcept;

 private:
  std::vector<Keyframe> frames_;
  std::array<double, kAxisCount> initial_{};
  rt::Nanos period_ns_;
  rt::Nanos t0_ = -1;
  rt::Nanos next_ns_ = -1;
};

// Commands written by another thread (the automatic pilot, an instructor
// station inside the process) through a Latest<ExternalCommand>.
struct ExternalCommand {
  std::uint64_t seq = 0;
  std::array<float, kAxisCount> axes{};
  std::uint32_t valid_mask = 0xF;
  std::uint64_t buttons = 0;
  rt::Nanos t_ns = 0;
};

class ExternalSource final : public InceptorSource {
 public:
  explicit ExternalSource(const DeviceSpec& spec);
  void command(const ExternalCommand& c) noexcept { latest_.publish(c); }
  int fd() const noexcept override { return -1; }
  PollStatus poll(SourceOutput& out, rt::Nanos now) noexcept override;
  bool connected() const noexcept override { return true; }
  rt::Nanos next_event_ns() const noexcept override { return next_ns_; }
  std::string describe() const override { return "external commands"; }

 private:
  rt::Latest<ExternalCommand> latest_;
  std::uint64_t last_seq_ = 0;
  rt::Nanos period_ns_;
  rt::Nanos next_ns_ = 0;
};

// can-utils candump log (candump -l), played back through the same decoder
// as the live socket. Frame times keep their spacing; the first frame plays
// at the first poll plus time_offset_s.
class CandumpReplaySource final : public InceptorSource {
 public:
  CandumpReplaySource(const DeviceSpec& spec, std::istream& log, const std::string& file_name);
  int fd() const noexcept override { return -1; }
  PollStatus poll(SourceOutput& out, rt::Nanos now) noexcept override;
  rt::Nanos next_event_ns() const noexcept override;
  bool connected() const noexcept override { return true; }
  std::string describe() const override;
  std::size_t frames() const noexcept { return frames_.size(); }
  bool finished() const noexcept { return next_ >= frames_.size(); }

 private:
  CanDeviceDecoder decoder_;
  std::vector<CanFrame> frames_;
  std::size_t next_ = 0;
  rt::Nanos offset_ns_ = 0;
  rt::Nanos t0_ = 0;  // recording time + t0_ = play time
  bool anchored_ = false;
  std::string file_;
};

// An evemu-record text file, through the same decoder as the live device.
class EvdevReplaySource final : public InceptorSource {
 public:
  EvdevReplaySource(const DeviceSpec& spec, std::istream& in, const std::string& file_name);
  int fd() const noexcept override { return -1; }
  PollStatus poll(SourceOutput& out, rt::Nanos now) noexcept override;
  rt::Nanos next_event_ns() const noexcept override;
  bool connected() const noexcept override { return true; }
  std::string describe() const override;
  bool finished() const noexcept { return next_ >= rec_.events.size(); }

 private:
  EvdevRecording rec_;
  EvdevDecoder decoder_;
  std::size_t next_ = 0;
  rt::Nanos offset_ns_ = 0;
  rt::Nanos t0_ = 0;  // recording time + t0_ = play time
  bool anchored_ = false;
  std::string file_;
};

}  // namespace hsim::hal
