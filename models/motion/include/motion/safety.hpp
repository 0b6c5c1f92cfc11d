#pragma once
// The motion base's safety state machine.
//
//   Off --power--> Standby --engage--> Engaging --(at neutral)--> Engaged
//   Engaging/Engaged --pause|quit|fault|watchdog--> Parking --(at park)--> Standby
//                                                   (Fault if a fault caused it, Off if quit)
//   Fault (latched, platform at park) --reset--> Standby
//
// Engaging is a soft start: the actuator targets move from park to neutral on
// a raised-cosine profile over engage_time_s. Parking is a soft park: from
// wherever the actuators are, to park, over park_time_s. The actuator shaper
// downstream guarantees the limits whatever the profile. The watchdog parks
// the platform if no fresh vehicle state arrived for watchdog_timeout_s.
#include <cstdint>

#include "motion/params.hpp"

namespace hsim::motion {

enum class SafetyState : std::uint8_t { kOff = 0, kStandby = 1, kEngaging = 2, kEngaged = 3, kParking = 4, kFault = 5 };
enum class ParkReason : std::uint8_t { kNone = 0, kPause = 1, kQuit = 2, kFault = 3, kWatchdog = 4 };

const char* to_string(SafetyState s) noexcept;
const char* to_string(ParkReason r) noexcept;

// Operator and system requests for one step (level-triggered booleans).
struct SafetyCommand {
  bool power = false;   // Off -> Standby while true; false in Standby -> Off
  bool engage = false;  // Standby -> Engaging
  bool pause = false;   // park (back to Standby)
  bool quit = false;    // park, then Off
  bool fault = false;   // park, then latched Fault
  bool reset = false;   // Fault -> Standby (only at park)
};

struct SafetyInputs {
  SafetyCommand command;
  bool fresh_state = false;  // a new vehicle state arrived this step
  bool at_target = false;    // every actuator is at its profile target (from the drive)
};

class SafetyMachine {
 public:
  explicit SafetyMachine(const SafetyParams& p) noexcept : p_(p) {}
  // Returns the state after the step.
  SafetyState step(const SafetyInputs& in, double dt_s) noexcept;
  SafetyState state() const noexcept { return state_; }
  ParkReason park_reason() const noexcept { return reason_; }
  // Progress through Engaging or Parking, 0..1, raised-cosine shaped.
  double profile() const noexcept;
  double time_in_state_s() const noexcept { return t_state_; }
  double state_age_s() const noexcept { return age_; }
  bool watchdog_tripped() const noexcept { return watchdog_; }
  bool entered_this_step() const noexcept { return entered_; }
  void force_fault() noexcept { pending_fault_ = true; }

 private:
  void enter(SafetyState s) noexcept;
  void park(ParkReason r) noexcept;
  SafetyParams p_;
  SafetyState state_ = SafetyState::kOff;
  ParkReason reason_ = ParkReason::kNone;
  double t_state_ = 0.0;
  double age_ = 0.0;
  bool watchdog_ = false;
  bool entered_ = false;
  bool pending_fault_ = false;
  bool engage_latch_ = false;
};

}  // namespace hsim::motion
