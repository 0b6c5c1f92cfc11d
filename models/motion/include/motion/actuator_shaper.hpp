#pragma once
// Command shaper in actuator space. Whatever the target, every output sample
// satisfies lo <= x <= hi, |v| <= v_max and |a| <= a_max, with v and a the
// backward differences of the output (v_k = (x_k - x_{k-1}) / dt,
// a_k = (v_k - v_{k-1}) / dt), which is what a position-servoed actuator sees.
//
// Why it holds: the velocity chosen at each step lies in the intersection of
// [v - a_max dt, v + a_max dt], [-v_max, v_max] and the braking window
// [-v_stop(x - lo), v_stop(hi - x)], with v_stop(d) = sqrt(2 a_max d) -
// a_max dt / 2, the largest speed from which a discrete deceleration at a_max
// stops within d (the distance covered, this step included, is at most
// v^2/(2a) + v dt/2 + a dt^2/8). That invariant is preserved by one step of
// full braking, so the intersection is never empty. Inside the window the shaper tracks the target exactly
// (deadbeat with velocity feed-forward): it is transparent when no limit binds.
#include <array>

namespace hsim::motion {

struct AxisLimits {
  double lo = 0.0, hi = 0.0;  // position window
  double v_max = 0.0, a_max = 0.0;
};

class ActuatorShaper1 {
 public:
  void reset(double x) noexcept {
    x_ = x;
    v_ = 0.0;
    a_ = 0.0;
    target_prev_ = x;
    have_prev_ = false;
  }
  // One step towards `target`; returns the new position.
  double step(double target, const AxisLimits& lim, double dt_s) noexcept;
  double position() const noexcept { return x_; }
  double velocity() const noexcept { return v_; }
  double acceleration() const noexcept { return a_; }
  bool limited() const noexcept { return limited_; }

 private:
  double x_ = 0.0, v_ = 0.0, a_ = 0.0;
  double target_prev_ = 0.0;
  bool have_prev_ = false;
  bool limited_ = false;
};

double stopping_speed(double distance, double a_max, double dt_s) noexcept;

template <std::size_t N>
class ActuatorShaper {
 public:
  void reset(const std::array<double, N>& x) noexcept {
    for (std::size_t i = 0; i < N; ++i) axes_[i].reset(x[i]);
  }
  const std::array<double, N>& step(const std::array<double, N>& target, const AxisLimits& lim, double dt_s) noexcept {
    limited_ = false;
    for (std::size_t i = 0; i < N; ++i) {
      x_[i] = axes_[i].step(target[i], lim, dt_s);
      v_[i] = axes_[i].velocity();
      a_[i] = axes_[i].acceleration();
      limited_ = limited_ || axes_[i].limited();
    }
    return x_;
  }
  const std::array<double, N>& position() const noexcept { return x_; }
  const std::array<double, N>& velocity() const noexcept { return v_; }
  const std::array<double, N>& acceleration() const noexcept { return a_; }
  bool limited() const noexcept { return limited_; }

 private:
  std::array<ActuatorShaper1, N> axes_{};
  std::array<double, N> x_{}, v_{}, a_{};
  bool limited_ = false;
};

}  // namespace hsim::motion
