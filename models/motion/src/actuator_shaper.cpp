#include "motion/actuator_shaper.hpp"

#include <algorithm>
#include <cmath>

namespace hsim::motion {

double stopping_speed(double distance, double a_max, double dt_s) noexcept {
  // Braking at a_max from v, one step of dt at a time, covers (own step
  // included) at most v^2/(2a) + v dt/2 + a dt^2/8; solving for v gives
  // sqrt(2 a d) - a dt / 2, which also keeps v dt <= d.
  if (distance <= 0.0) return 0.0;
  return std::max(0.0, std::sqrt(2.0 * a_max * distance) - 0.5 * a_max * dt_s);
}

double ActuatorShaper1::step(double target, const AxisLimits& lim, double dt_s) noexcept {
  // A non-finite target is treated as "hold": brake to a stop.
  const bool finite = std::isfinite(target);
  const double t = finite ? std::clamp(target, lim.lo, lim.hi) : x_;
  const double v_ff = (finite && have_prev_) ? (t - target_prev_) / dt_s : 0.0;
  target_prev_ = t;
  have_prev_ = finite;

  // Desired velocity: feed-forward plus the deadbeat / time-optimal correction.
  const double e = t - x_ - v_ff * dt_s;
  // (Below a_max dt the deadbeat step itself is a legal one-step stop.)
  const double corr = std::copysign(
      std::min(std::abs(e) / dt_s, std::max(stopping_speed(std::abs(e), lim.a_max, dt_s), lim.a_max * dt_s)), e);
  const double v_des = finite ? v_ff + corr : 0.0;

  // Hard window, shrunk by a relative hair so round-off cannot leave it.
  const double shrink = 1.0 - 1e-9;
  const double v_hi = std::min(
      {v_ + lim.a_max * dt_s * shrink, lim.v_max * shrink, stopping_speed(lim.hi - x_, lim.a_max, dt_s) * shrink});
  const double v_lo = std::max(
      {v_ - lim.a_max * dt_s * shrink, -lim.v_max * shrink, -stopping_speed(x_ - lim.lo, lim.a_max, dt_s) * shrink});
  double v = v_des;
  if (v_lo <= v_hi) {
    v = std::clamp(v_des, v_lo, v_hi);
  } else {
    // Only reachable if the state was put outside the invariant (reset at a
    // speed): brake as hard as allowed.
    v = v_ > 0.0 ? v_ - lim.a_max * dt_s : v_ + lim.a_max * dt_s;
  }
  limited_ = v != v_des;
  const double x_new = std::clamp(x_ + v * dt_s, lim.lo, lim.hi);
  const double v_new = (x_new - x_) / dt_s;
  a_ = (v_new - v_) / dt_s;
  v_ = v_new;
  x_ = x_new;
  return x_;
}

}  // namespace hsim::motion
