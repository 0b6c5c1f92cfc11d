#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "hal/inceptors/inceptor_rig.hpp"

namespace hsim::hal {

const char* device_kind_name(DeviceKind k) noexcept {
  switch (k) {
    case DeviceKind::kEvdev: return "evdev";
    case DeviceKind::kHidraw: return "hidraw";
    case DeviceKind::kCan: return "can";
    case DeviceKind::kUdp: return "udp";
    case DeviceKind::kScripted: return "scripted";
    case DeviceKind::kReplayCandump: return "replay_candump";
    case DeviceKind::kReplayEvdev: return "replay_evdev";
  }
  return "?";
}

std::string DeviceMatch::describe() const {
  std::string s;
  if (vendor != 0 || product != 0) s = fmt::format("{:04x}:{:04x}", vendor, product);
  if (!serial.empty()) s += (s.empty() ? "" : ":") + serial;
  if (!name.empty()) s += (s.empty() ? "" : " ") + fmt::format("\"{}\"", name);
  if (!path.empty()) s += (s.empty() ? "" : " ") + path;
  if (can_node >= 0) s += (s.empty() ? "" : " ") + fmt::format("node {}", can_node);
  return s.empty() ? "any" : s;
}

namespace {
AxisBinding identity_axis(Axis a) {
  AxisBinding b;
  b.axis = a;
  b.input = static_cast<std::uint32_t>(a);
  b.input_name = std::string(axis_name(a));
  b.cal.from_device = false;
  b.cal.centred = a != Axis::kCollective;
  b.cal.min = axis_min(a);
  b.cal.max = axis_max(a);
  b.cal.centre = 0.5 * (b.cal.min + b.cal.max);
  return b;
}
}  // namespace

void add_default_bindings(DeviceSpec& d) {
  if (!d.axes.empty() || !d.buttons.empty()) return;
  switch (d.kind) {
    case DeviceKind::kCan:
    case DeviceKind::kReplayCandump:
      if (d.protocol != CanProtocol::kCanAerospace) return;
      for (const auto& [axis, id] :
           {std::pair{Axis::kCyclicX, kCasPitchControl}, std::pair{Axis::kCyclicY, kCasRollControl},
            std::pair{Axis::kPedals, kCasYawControl}, std::pair{Axis::kCollective, kCasCollectiveControl}}) {
        AxisBinding b;
        b.axis = axis;
        b.input = id;
        b.input_name = std::to_string(id);
        b.cal.from_device = false;
        b.cal.min = -1.0;
        b.cal.centre = 0.0;
        b.cal.max = 1.0;
        b.cal.centred = axis != Axis::kCollective;  // collective -1..+1 -> 0..1
        b.cal.invert = axis == Axis::kCyclicX;      // CANaerospace pitch control is aft positive
        d.axes.push_back(b);
      }
      return;
    case DeviceKind::kUdp:
    case DeviceKind::kScripted:
      for (std::size_t i = 0; i < kAxisCount; ++i) d.axes.push_back(identity_axis(static_cast<Axis>(i)));
      for (std::size_t i = 0; i < kButtonCount; ++i) {
        ButtonBinding b;
        b.button = static_cast<Button>(i);
        b.input = static_cast<std::uint32_t>(i);
        b.input_name = std::string(button_name(b.button));
        d.buttons.push_back(b);
      }
      return;
    default: return;
  }
}

rt::Nanos stale_after_ns(const RigSpec& rig, double period_ms) noexcept {
  const double ms = std::min(rig.stale_max_ms, rig.stale_periods * std::max(0.0, period_ms));
  return static_cast<rt::Nanos>(std::llround((ms > 0.0 ? ms : rig.stale_max_ms) * 1e6));
}

}  // namespace hsim::hal
