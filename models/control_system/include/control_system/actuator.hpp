#pragma once
// A servo actuator: second-order linear dynamics from command to position,
//
//   x'' = wn^2 (u - x) - 2 zeta wn x',
//
// discretised exactly for a command held over each step (zero-order hold:
// the state-transition matrix and input vector are the matrix exponential
// of the continuous system, computed once), then a rate limit (the servo
// valve's flow: |x'| <= rate_limit, the ram moves at that rate while it
// binds) and position limits (the ram's stroke: x in [min, max], stopped at
// the stop). Units are the actuator's own (metres of ram travel, or radians
// of blade pitch for an actuator given in blade-angle units).
#include <cstdint>
#include <limits>

#include "common/param_error.hpp"

namespace hsim::control_system {

struct ActuatorParams {
  double natural_frequency_radps = 50.0;
  double damping_ratio = 0.7;
  double rate_limit_per_s = std::numeric_limits<double>::infinity();  // > 0; infinity: none
  double position_min = -std::numeric_limits<double>::infinity();
  double position_max = std::numeric_limits<double>::infinity();
  // Empty if valid, else "key: what" (natural_frequency_radps, damping_ratio,
  // rate_limit_per_s, position_min/position_max).
  common::Validation validate() const;
};

class Actuator {
 public:
  // `p` must be valid (validate()); dt_s > 0, the step it is called with.
  Actuator(const ActuatorParams& p, double dt_s);

  // At rest at `position` (clamped into the stroke).
  void reset(double position) noexcept;
  // One step with the command held: returns the new position.
  double step(double command) noexcept;

  double position() const noexcept { return x_; }
  double rate() const noexcept { return v_; }
  // This step's rate limit or a stop bound the motion.
  bool rate_limited() const noexcept { return rate_limited_; }
  bool at_stop() const noexcept { return at_stop_; }
  // Steps on which the rate limit bound, since reset.
  std::uint64_t rate_limited_steps() const noexcept { return rate_limited_steps_; }
  const ActuatorParams& params() const noexcept { return p_; }

 private:
  ActuatorParams p_;
  // x_{k+1} = f00 x + f01 v + g0 u, v_{k+1} = f10 x + f11 v + g1 u.
  double f00_ = 1.0, f01_ = 0.0, f10_ = 0.0, f11_ = 1.0, g0_ = 0.0, g1_ = 0.0;
  double dt_ = 0.0;
  double x_ = 0.0, v_ = 0.0;
  bool rate_limited_ = false, at_stop_ = false;
  std::uint64_t rate_limited_steps_ = 0;
};

}  // namespace hsim::control_system
