#include "motion/safety.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace hsim::motion {

const char* to_string(SafetyState s) noexcept {
  switch (s) {
    case SafetyState::kOff: return "off";
    case SafetyState::kStandby: return "standby";
    case SafetyState::kEngaging: return "engaging";
    case SafetyState::kEngaged: return "engaged";
    case SafetyState::kParking: return "parking";
    case SafetyState::kFault: return "fault";
  }
  return "?";
}
const char* to_string(ParkReason r) noexcept {
  switch (r) {
    case ParkReason::kNone: return "none";
    case ParkReason::kPause: return "pause";
    case ParkReason::kQuit: return "quit";
    case ParkReason::kFault: return "fault";
    case ParkReason::kWatchdog: return "watchdog";
  }
  return "?";
}

void SafetyMachine::enter(SafetyState s) noexcept {
  state_ = s;
  t_state_ = 0.0;
  entered_ = true;
}

void SafetyMachine::park(ParkReason r) noexcept {
  reason_ = r;
  engage_latch_ = true;
  enter(SafetyState::kParking);
}

double SafetyMachine::profile() const noexcept {
  const double T = state_ == SafetyState::kEngaging ? p_.engage_time_s : p_.park_time_s;
  const double s = std::clamp(t_state_ / T, 0.0, 1.0);
  return 0.5 - 0.5 * std::cos(std::numbers::pi * s);
}

SafetyState SafetyMachine::step(const SafetyInputs& in, double dt_s) noexcept {
  entered_ = false;
  t_state_ += dt_s;
  age_ = in.fresh_state ? 0.0 : age_ + dt_s;
  const SafetyCommand& c = in.command;
  const bool fault = c.fault || pending_fault_;
  pending_fault_ = false;
  const bool stale = age_ >= p_.watchdog_timeout_s;
  // After a park, engage must be released and asserted again.
  if (!c.engage) engage_latch_ = false;
  const bool engage_edge = c.engage && !engage_latch_;

  switch (state_) {
    case SafetyState::kOff:
      if (fault) {
        reason_ = ParkReason::kFault;
        enter(SafetyState::kFault);
      } else if (c.power && !c.quit) {
        enter(SafetyState::kStandby);
      }
      break;
    case SafetyState::kStandby:
      watchdog_ = false;
      if (fault) {
        reason_ = ParkReason::kFault;
        enter(SafetyState::kFault);
      } else if (c.quit || !c.power) {
        enter(SafetyState::kOff);
      } else if (engage_edge && !c.pause && !stale) {
        reason_ = ParkReason::kNone;
        enter(SafetyState::kEngaging);
      }
      break;
    case SafetyState::kEngaging:
    case SafetyState::kEngaged:
      if (fault) {
        park(ParkReason::kFault);
      } else if (c.quit || !c.power) {
        park(ParkReason::kQuit);
      } else if (stale) {
        watchdog_ = true;
        park(ParkReason::kWatchdog);
      } else if (c.pause) {
        park(ParkReason::kPause);
      } else if (state_ == SafetyState::kEngaging && t_state_ >= p_.engage_time_s && in.at_target) {
        enter(SafetyState::kEngaged);
      }
      break;
    case SafetyState::kParking:
      if (fault) reason_ = ParkReason::kFault;  // keep parking; the fault latches at park
      if (c.quit && reason_ != ParkReason::kFault) reason_ = ParkReason::kQuit;
      if (t_state_ >= p_.park_time_s && in.at_target) {
        if (reason_ == ParkReason::kFault)
          enter(SafetyState::kFault);
        else if (reason_ == ParkReason::kQuit)
          enter(SafetyState::kOff);
        else
          enter(SafetyState::kStandby);
      }
      break;
    case SafetyState::kFault:
      if (c.reset && !fault) {
        reason_ = ParkReason::kNone;
        enter(SafetyState::kStandby);
      }
      break;
  }
  return state_;
}

}  // namespace hsim::motion
