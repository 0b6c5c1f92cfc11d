#pragma once
// What lies between the cockpit and the blades, in the order a control
// input meets it:
//
//   inceptors --[inceptor delay]--> AFCS mix + rigging --> blade pitch asked
//     --[actuator delay]--> mixer --> 3 main-rotor actuators --> swashplate --> main-rotor blades
//                                 \-> tail-rotor actuator --------------------> tail-rotor blades
//
// The delays are whole ticks (controls/delay.hpp); the actuators are servos
// with rate and position limits (controls/actuator.hpp); the swashplate mixes
// and unmixes with its phase angle (controls/swashplate.hpp). Built off the
// periodic path; step() allocates nothing.
#include <array>
#include <cstddef>
#include <cstdint>

#include "common/param_error.hpp"
#include "control_system/actuator.hpp"
#include "control_system/delay.hpp"
#include "control_system/swashplate.hpp"

namespace hsim::control_system {

struct BladePitch {
  CyclicPitch main;
  double tail_rad = 0.0;
};

struct ControlSystemParams {
  std::size_t inceptor_delay_ticks = 0;  // cockpit -> control system
  std::size_t actuator_delay_ticks = 0;  // control system -> actuators
  SwashplateParams swashplate;
  std::array<ActuatorParams, 3> main_actuators;  // metres of ram travel, in the swashplate's order
  ActuatorParams tail_actuator;                  // radians of tail-rotor blade pitch
  // Empty if valid, else the key within the control system's section:
  // "swashplate.phase_deg", "main_actuator[2].rate_limit_per_s", ...
  common::Validation validate() const;
};

class ControlSystem {
 public:
  static constexpr std::size_t kInceptorAxes = 4;
  using Stick = std::array<double, kInceptorAxes>;

  // `p` must be valid; dt_s the step.
  ControlSystem(const ControlSystemParams& p, double dt_s);

  // At rest: the actuators where they give `at`, the delays full of `at`
  // and of `stick` (a trimmed start has no transient).
  void reset(const BladePitch& at, const Stick& stick) noexcept;
  // The cockpit's controls as the control system receives them.
  const Stick& delay_inceptors(const Stick& stick) noexcept { return inceptor_delay_.step(stick); }
  // One step: the blade pitch asked (after the AFCS mix and the rigging) ->
  // what the blades get.
  BladePitch step(const BladePitch& asked) noexcept;

  // This step: bit i (0..2) a main-rotor actuator, bit 3 the tail-rotor one.
  std::uint8_t rate_limited() const noexcept { return rate_limited_; }
  std::uint8_t at_stop() const noexcept { return at_stop_; }
  // Since reset: steps on which each actuator's rate limit bound (same order).
  std::array<std::uint64_t, 4> rate_limited_steps() const noexcept;
  const ControlSystemParams& params() const noexcept { return p_; }

 private:
  ControlSystemParams p_;
  Swashplate plate_;
  std::array<Actuator, 3> main_;
  Actuator tail_;
  TickDelay<Stick> inceptor_delay_;
  TickDelay<BladePitch> actuator_delay_;
  std::uint8_t rate_limited_ = 0, at_stop_ = 0;
};

}  // namespace hsim::control_system
