#include "hal/loading/loader_inceptor_source.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

namespace hsim::hal {

namespace {
// Report button bits (docs/control-loading.md) -> sample buttons.
constexpr std::array<Button, 5> kReportButtons{Button::kTrimRelease, Button::kBeepTrimFwd, Button::kBeepTrimAft,
                                               Button::kBeepTrimLeft, Button::kBeepTrimRight};
}  // namespace

LoaderInceptorSource::LoaderInceptorSource(const std::array<LoaderTravel, kLoaderAxes>& travel,
                                           std::int64_t timeout_ns) noexcept
    : travel_(travel), link_(timeout_ns) {}

std::string LoaderInceptorSource::open(const std::string& host, std::uint16_t port, const std::string& bind_address) {
  where_ = fmt::format("{}:{}", host, port);
  return link_.open(host, port, bind_address);
}

double LoaderInceptorSource::to_normalised(std::size_t axis, double position_m) const noexcept {
  const LoaderTravel& t = travel_[axis];
  const double u = std::clamp((position_m - t.min_m) / (t.max_m - t.min_m), 0.0, 1.0);
  const auto a = static_cast<Axis>(axis);
  return axis_min(a) + u * (axis_max(a) - axis_min(a));
}

double LoaderInceptorSource::to_metres(std::size_t axis, double normalised) const noexcept {
  const LoaderTravel& t = travel_[axis];
  const auto a = static_cast<Axis>(axis);
  const double u = std::clamp((normalised - axis_min(a)) / (axis_max(a) - axis_min(a)), 0.0, 1.0);
  return t.min_m + u * (t.max_m - t.min_m);
}

PollStatus LoaderInceptorSource::poll(SourceOutput& out, rt::Nanos now) noexcept {
  if (link_.fd() < 0) return PollStatus::kOk;
  last_ = link_.poll(now);
  // Only a report we have not seen yet is an input; a silent loader is left
  // to the hub's staleness (and to `last_.stale`, the link's own timeout).
  if (last_.stale || !link_.monitor().ever_seen() || (have_seq_ && last_.seq == last_seq_)) return PollStatus::kOk;
  if (have_seq_) counters_.sequence_gaps += static_cast<std::uint32_t>(last_.seq - last_seq_ - 1u);
  have_seq_ = true;
  last_seq_ = last_.seq;
  ++counters_.frames;
  for (std::size_t i = 0; i < kLoaderAxes; ++i) {
    if (!std::isfinite(last_.position_m[i])) {
      ++counters_.rejected_nonfinite;
      return PollStatus::kOk;
    }
  }
  ++counters_.accepted;
  for (std::size_t i = 0; i < kLoaderAxes; ++i) {
    out.set_axis(static_cast<Axis>(i), to_normalised(i, last_.position_m[i]), last_.receive_ns, last_.position_m[i]);
  }
  for (std::size_t b = 0; b < kReportButtons.size(); ++b) {
    out.set_button(kReportButtons[b], (last_.buttons >> b) & 1u, last_.receive_ns);
  }
  out.t_read_ns = now;
  return PollStatus::kOk;
}

std::string LoaderInceptorSource::describe() const {
  return fmt::format("control loader (HSCL) at {}", where_.empty() ? std::string("-") : where_);
}

RigSpec LoaderInceptorSource::rig_spec(double report_period_ms, double stale_max_ms, double failed_after_ms) {
  RigSpec rig;
  rig.name = "control-loader";
  rig.stale_max_ms = stale_max_ms;
  rig.failed_after_ms = failed_after_ms;
  DeviceSpec d;
  d.name = "control-loader";
  d.kind = DeviceKind::kUdp;  // HSCL over UDP; the bindings are the identity
  d.period_ms = report_period_ms;
  for (std::size_t i = 0; i < kLoaderAxes; ++i) {
    AxisBinding b;
    b.axis = static_cast<Axis>(i);
    b.input = static_cast<std::uint32_t>(i);
    b.input_name = std::string(axis_name(b.axis));
    d.axes.push_back(b);
  }
  for (Button btn : kReportButtons) {
    ButtonBinding b;
    b.button = btn;
    b.input = static_cast<std::uint32_t>(btn);
    b.input_name = std::string(button_name(btn));
    d.buttons.push_back(b);
  }
  rig.devices.push_back(d);
  return rig;
}

}  // namespace hsim::hal
