#include "hal/inceptors/inceptor_scripted.hpp"

#include <algorithm>
#include <istream>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

namespace hsim::hal {

std::vector<Keyframe> parse_script(std::istream& in, const std::string& file_name) {
  std::vector<Keyframe> frames;
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (const auto h = line.find('#'); h != std::string::npos) line.erase(h);
    std::istringstream ss(line);
    std::vector<std::string> tok;
    for (std::string t; ss >> t;) tok.push_back(t);
    if (tok.empty()) continue;
    auto fail = [&](const std::string& what) {
      throw std::runtime_error(fmt::format("{}:{}: {}", file_name, n, what));
    };
    if (tok.size() < 5 || tok.size() > 7)
      fail("expected: t_s cyclic_x cyclic_y collective pedals [buttons] [step|ramp]");
    Keyframe k;
    try {
      k.t_s = std::stod(tok[0]);
    } catch (const std::exception&) {
      fail("t_s is not a number");
    }
    if (!std::isfinite(k.t_s) || k.t_s < 0.0) fail("t_s must be >= 0");
    if (!frames.empty() && k.t_s < frames.back().t_s) fail("keyframes must be in time order");
    for (std::size_t a = 0; a < kAxisCount; ++a) {
      const std::string& t = tok[1 + a];
      if (t == "-") continue;
      double v = 0.0;
      try {
        std::size_t used = 0;
        v = std::stod(t, &used);
        if (used != t.size()) throw std::invalid_argument(t);
      } catch (const std::exception&) {
        fail(fmt::format("{}: '{}' is not a number", axis_name(static_cast<Axis>(a)), t));
      }
      const Axis ax = static_cast<Axis>(a);
      if (!std::isfinite(v) || v < axis_min(ax) || v > axis_max(ax)) {
        fail(fmt::format("{} = {} outside [{}, {}]", axis_name(ax), v, axis_min(ax), axis_max(ax)));
      }
      k.axes[a] = v;
    }
    for (std::size_t i = 5; i < tok.size(); ++i) {
      if (tok[i] == "ramp") {
        k.ramp = true;
      } else if (tok[i] == "step") {
        k.ramp = false;
      } else if (tok[i] != "-") {
        std::string_view rest = tok[i];
        while (!rest.empty()) {
          const auto plus = rest.find('+');
          const std::string_view name = rest.substr(0, plus);
          Button b{};
          if (!parse_button(name, b)) fail(fmt::format("unknown button '{}'", name));
          k.buttons |= button_bit(b);
          rest = plus == std::string_view::npos ? std::string_view{} : rest.substr(plus + 1);
        }
      }
    }
    frames.push_back(k);
  }
  return frames;
}

namespace {
rt::Nanos period_of(const DeviceSpec& spec) {
  return static_cast<rt::Nanos>(std::llround(std::max(0.1, spec.period_ms > 0.0 ? spec.period_ms : 10.0) * 1e6));
}
}  // namespace

ScriptedSource::ScriptedSource(const DeviceSpec& spec, std::vector<Keyframe> frames, double initial_collective)
    : frames_(std::move(frames)), period_ns_(period_of(spec)) {
  initial_ = {0.0, 0.0, std::clamp(initial_collective, 0.0, 1.0), 0.0};
}

void ScriptedSource::evaluate(double t_s, std::array<double, kAxisCount>& axes, std::uint64_t& buttons) const noexcept {
  axes = initial_;
  buttons = 0;
  // Walk the keyframes, keeping per axis the last value set and when.
  std::array<double, kAxisCount> prev_t{};
  for (const Keyframe& k : frames_) {
    if (k.t_s > t_s) {
      if (k.ramp) {
        for (std::size_t a = 0; a < kAxisCount; ++a) {
          if (std::isnan(k.axes[a])) continue;
          const double span = k.t_s - prev_t[a];
          const double f = span > 0.0 ? (t_s - prev_t[a]) / span : 1.0;
          axes[a] = axes[a] + std::clamp(f, 0.0, 1.0) * (k.axes[a] - axes[a]);
        }
      }
      break;
    }
    for (std::size_t a = 0; a < kAxisCount; ++a) {
      if (!std::isnan(k.axes[a])) {
        axes[a] = k.axes[a];
        prev_t[a] = k.t_s;
      }
    }
    buttons = k.buttons;
  }
}

PollStatus ScriptedSource::poll(SourceOutput& out, rt::Nanos now) noexcept {
  if (t0_ < 0) {
    t0_ = now;
    next_ns_ = now;
  }
  if (now < next_ns_) return PollStatus::kOk;
  std::array<double, kAxisCount> axes{};
  std::uint64_t buttons = 0;
  evaluate(static_cast<double>(now - t0_) * 1e-9, axes, buttons);
  for (std::size_t a = 0; a < kAxisCount; ++a) out.set_axis(static_cast<Axis>(a), axes[a], now);
  for (std::size_t b = 0; b < kButtonCount; ++b) {
    out.set_button(static_cast<Button>(b), (buttons & button_bit(static_cast<Button>(b))) != 0, now);
  }
  out.t_read_ns = now;
  out.flags |= kStatusReplay;
  ++counters_.frames;
  ++counters_.accepted;
  while (next_ns_ <= now) next_ns_ += period_ns_;
  return PollStatus::kOk;
}

rt::Nanos ScriptedSource::next_event_ns() const noexcept { return t0_ < 0 ? 0 : next_ns_; }

std::string ScriptedSource::describe() const { return fmt::format("script of {} keyframes", frames_.size()); }

ExternalSource::ExternalSource(const DeviceSpec& spec) : period_ns_(period_of(spec)) {}

PollStatus ExternalSource::poll(SourceOutput& out, rt::Nanos now) noexcept {
  ExternalCommand c;
  if (now >= next_ns_) next_ns_ = now + period_ns_;
  if (latest_.read(c) == 0 || c.seq == last_seq_) return PollStatus::kOk;
  last_seq_ = c.seq;
  ++counters_.frames;
  for (std::size_t a = 0; a < kAxisCount; ++a) {
    if ((c.valid_mask & (1u << a)) == 0) continue;
    const Axis ax = static_cast<Axis>(a);
    if (!std::isfinite(c.axes[a])) {
      ++counters_.rejected_nonfinite;
      return PollStatus::kOk;
    }
    if (c.axes[a] < axis_min(ax) || c.axes[a] > axis_max(ax)) {
      ++counters_.rejected_range;
      return PollStatus::kOk;
    }
  }
  const rt::Nanos t = c.t_ns != 0 ? c.t_ns : now;
  for (std::size_t a = 0; a < kAxisCount; ++a) {
    if ((c.valid_mask & (1u << a)) != 0) out.set_axis(static_cast<Axis>(a), c.axes[a], t);
  }
  for (std::size_t b = 0; b < kButtonCount; ++b) {
    out.set_button(static_cast<Button>(b), (c.buttons & button_bit(static_cast<Button>(b))) != 0, t);
  }
  out.t_read_ns = now;
  ++counters_.accepted;
  return PollStatus::kOk;
}

// ---- candump replay
CandumpReplaySource::CandumpReplaySource(const DeviceSpec& spec, std::istream& log, const std::string& file_name)
    : decoder_(spec), offset_ns_(static_cast<rt::Nanos>(std::llround(spec.time_offset_s * 1e9))), file_(file_name) {
  std::string line;
  std::string iface;
  int n = 0;
  while (std::getline(log, line)) {
    ++n;
    if (line.empty() || line[0] == '#') continue;
    CanFrame f;
    if (!parse_candump_line(line, f, &iface)) {
      throw std::runtime_error(fmt::format("{}:{}: not a candump log line: {}", file_name, n, line.substr(0, 80)));
    }
    if (!spec.interface.empty() && iface != spec.interface) continue;
    if (!frames_.empty() && f.t_kernel_ns < frames_.back().t_kernel_ns) {
      throw std::runtime_error(fmt::format("{}:{}: time goes backwards", file_name, n));
    }
    frames_.push_back(f);
  }
}

PollStatus CandumpReplaySource::poll(SourceOutput& out, rt::Nanos now) noexcept {
  if (frames_.empty()) return PollStatus::kOk;
  if (!anchored_) {
    t0_ = now + offset_ns_ - frames_.front().t_kernel_ns;
    anchored_ = true;
  }
  out.flags |= kStatusReplay;
  while (next_ < frames_.size() && frames_[next_].t_kernel_ns + t0_ <= now) {
    CanFrame f = frames_[next_++];
    f.t_kernel_ns += t0_;
    decoder_.handle(f, out, counters_);
  }
  out.t_read_ns = now;
  return PollStatus::kOk;
}

rt::Nanos CandumpReplaySource::next_event_ns() const noexcept {
  if (!anchored_) return 0;
  return next_ < frames_.size() ? frames_[next_].t_kernel_ns + t0_ : -1;
}

std::string CandumpReplaySource::describe() const {
  return fmt::format("candump replay {} ({} frames)", file_, frames_.size());
}

// ---- evdev replay
EvdevReplaySource::EvdevReplaySource(const DeviceSpec& spec, std::istream& in, const std::string& file_name)
    : rec_(parse_evemu(in, file_name)),
      decoder_(spec),
      offset_ns_(static_cast<rt::Nanos>(std::llround(spec.time_offset_s * 1e9))),
      file_(file_name) {
  for (const auto& a : rec_.abs) decoder_.set_abs_range(a.code, a.min, a.max);
}

PollStatus EvdevReplaySource::poll(SourceOutput& out, rt::Nanos now) noexcept {
  if (rec_.events.empty()) return PollStatus::kOk;
  if (!anchored_) {
    t0_ = now + offset_ns_ - rec_.events.front().t_ns;
    anchored_ = true;
  }
  out.flags |= kStatusReplay;
  while (next_ < rec_.events.size() && rec_.events[next_].t_ns + t0_ <= now) {
    EvdevEvent e = rec_.events[next_++];
    e.t_ns += t0_;
    decoder_.handle(e, out, counters_);
  }
  out.t_read_ns = now;
  return PollStatus::kOk;
}

rt::Nanos EvdevReplaySource::next_event_ns() const noexcept {
  if (!anchored_) return 0;
  return next_ < rec_.events.size() ? rec_.events[next_].t_ns + t0_ : -1;
}

std::string EvdevReplaySource::describe() const {
  return fmt::format("evemu replay {} \"{}\" {:04x}:{:04x} ({} events)", file_, rec_.name, rec_.vendor, rec_.product,
                     rec_.events.size());
}

}  // namespace hsim::hal
