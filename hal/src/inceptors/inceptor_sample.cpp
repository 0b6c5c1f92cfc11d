#include <array>
#include <string_view>

#include "hal/inceptors/inceptor_rig.hpp"
#include "hal/inceptors/inceptor_sample.hpp"

namespace hsim::hal {

namespace {
constexpr std::array<std::string_view, kAxisCount> kAxisNames = {"cyclic_x", "cyclic_y", "collective", "pedals"};
constexpr std::array<std::string_view, kButtonCount> kButtonNames = {"trim_release",
                                                                     "beep_trim_fwd",
                                                                     "beep_trim_aft",
                                                                     "beep_trim_left",
                                                                     "beep_trim_right",
                                                                     "afcs_engage",
                                                                     "afcs_disengage",
                                                                     "pedal_trim_release",
                                                                     "collective_trim_release",
                                                                     "collective_beep_up",
                                                                     "collective_beep_down",
                                                                     "altitude_hold",
                                                                     "hover_hold",
                                                                     "go_around",
                                                                     "cargo_release",
                                                                     "radio_ptt",
                                                                     "ics_ptt"};
}  // namespace

std::string_view axis_name(Axis a) noexcept { return kAxisNames[static_cast<std::size_t>(a)]; }

bool parse_axis(std::string_view name, Axis& out) noexcept {
  for (std::size_t i = 0; i < kAxisNames.size(); ++i) {
    if (kAxisNames[i] == name) {
      out = static_cast<Axis>(i);
      return true;
    }
  }
  return false;
}

std::string_view button_name(Button b) noexcept {
  const auto i = static_cast<std::size_t>(b);
  return i < kButtonNames.size() ? kButtonNames[i] : std::string_view{"?"};
}

bool parse_button(std::string_view name, Button& out) noexcept {
  for (std::size_t i = 0; i < kButtonNames.size(); ++i) {
    if (kButtonNames[i] == name) {
      out = static_cast<Button>(i);
      return true;
    }
  }
  return false;
}

std::string_view channel_state_name(ChannelState s) noexcept {
  switch (s) {
    case ChannelState::kNoSource: return "no-source";
    case ChannelState::kWaiting: return "waiting";
    case ChannelState::kValid: return "valid";
    case ChannelState::kStale: return "stale";
    case ChannelState::kFailed: return "failed";
  }
  return "?";
}

std::string_view failsafe_name(FailSafe f) noexcept {
  switch (f) {
    case FailSafe::kNone: return "none";
    case FailSafe::kHoldAttitude: return "hold_attitude";
    case FailSafe::kFreeze: return "freeze";
  }
  return "?";
}

bool parse_failsafe(std::string_view name, FailSafe& out) noexcept {
  if (name == "hold_attitude") {
    out = FailSafe::kHoldAttitude;
  } else if (name == "freeze") {
    out = FailSafe::kFreeze;
  } else {
    return false;
  }
  return true;
}

void fill_missing(InceptorSample& into, const InceptorSample& from, std::uint8_t device) noexcept {
  bool filled = false;
  for (std::size_t a = 0; a < kAxisCount; ++a) {
    if (into.axes[a].state != ChannelState::kNoSource || from.axes[a].state == ChannelState::kNoSource) continue;
    into.axes[a] = from.axes[a];
    into.axes[a].device = device;
    filled = true;
  }
  const bool into_valid = into.buttons_state == ChannelState::kValid;
  const bool from_valid = from.buttons_state == ChannelState::kValid;
  into.buttons = (into_valid ? into.buttons : 0) | (from_valid ? from.buttons : 0);
  // The better of the two states: valid over stale over failed over waiting over none.
  const auto rank = [](ChannelState st) noexcept {
    switch (st) {
      case ChannelState::kValid: return 4;
      case ChannelState::kStale: return 3;
      case ChannelState::kFailed: return 2;
      case ChannelState::kWaiting: return 1;
      case ChannelState::kNoSource: return 0;
    }
    return 0;
  };
  if (rank(from.buttons_state) > rank(into.buttons_state)) into.buttons_state = from.buttons_state;
  if (filled && into.failsafe == FailSafe::kNone) into.failsafe = from.failsafe;
  into.status |= from.status;
  if (from.t_kernel_ns > into.t_kernel_ns) into.t_kernel_ns = from.t_kernel_ns;
  into.seq += from.seq;
}

}  // namespace hsim::hal
