#include "control_system/actuator.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Core>
#include <unsupported/Eigen/MatrixFunctions>

namespace hsim::control_system {

common::Validation ActuatorParams::validate() const {
  using common::ParamError;
  if (!(natural_frequency_radps > 0.0 && std::isfinite(natural_frequency_radps))) {
    return ParamError{"natural_frequency_radps", "must be > 0 (the actuator's bandwidth)"};
  }
  if (!(damping_ratio > 0.0 && damping_ratio <= 10.0)) return ParamError{"damping_ratio", "must be in (0, 10]"};
  if (!(rate_limit_per_s > 0.0)) return ParamError{"rate_limit_per_s", "must be > 0 (leave it out for no limit)"};
  if (std::isnan(position_min) || std::isnan(position_max) || !(position_min < position_max)) {
    return ParamError{"position_min", "must be below position_max"};
  }
  return {};
}

Actuator::Actuator(const ActuatorParams& p, double dt_s) : p_(p), dt_(dt_s) {
  // exp([[A, B], [0, 0]] dt) = [[Phi, Gamma], [0, 1]]: the exact hold-equivalent.
  const double w = p.natural_frequency_radps, z = p.damping_ratio;
  Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
  m(0, 1) = 1.0;
  m(1, 0) = -w * w;
  m(1, 1) = -2.0 * z * w;
  m(1, 2) = w * w;
  const Eigen::Matrix3d e = (m * dt_s).exp();
  f00_ = e(0, 0);
  f01_ = e(0, 1);
  f10_ = e(1, 0);
  f11_ = e(1, 1);
  g0_ = e(0, 2);
  g1_ = e(1, 2);
  reset(0.0);
}

void Actuator::reset(double position) noexcept {
  x_ = std::clamp(position, p_.position_min, p_.position_max);
  v_ = 0.0;
  rate_limited_ = at_stop_ = false;
  rate_limited_steps_ = 0;
}

double Actuator::step(double u) noexcept {
  double x = f00_ * x_ + f01_ * v_ + g0_ * u;
  double v = f10_ * x_ + f11_ * v_ + g1_ * u;
  rate_limited_ = false;
  const double r = p_.rate_limit_per_s;
  if (std::abs(v) > r || std::abs(x - x_) > r * dt_) {
    // The valve is wide open: the ram moves at the limit rate this step.
    rate_limited_ = true;
    ++rate_limited_steps_;
    const double dir = (x - x_) != 0.0 ? std::copysign(1.0, x - x_) : std::copysign(1.0, v);
    const double moved = std::min(std::abs(x - x_), r * dt_);
    x = x_ + dir * moved;
    v = std::clamp(v, -r, r);
  }
  at_stop_ = false;
  if (x <= p_.position_min || x >= p_.position_max) {
    at_stop_ = true;
    x = std::clamp(x, p_.position_min, p_.position_max);
    v = 0.0;
  }
  x_ = x;
  v_ = v;
  return x_;
}

}  // namespace hsim::control_system
