#include "control_system/swashplate.hpp"

#include <cmath>
#include <numbers>

#include <Eigen/LU>

namespace hsim::control_system {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

Eigen::Matrix3d mixing(const std::array<double, 3>& azimuth_deg) {
  Eigen::Matrix3d m;
  for (int i = 0; i < 3; ++i) {
    const double a = azimuth_deg[static_cast<std::size_t>(i)] * kDeg;
    m(i, 0) = 1.0;
    m(i, 1) = std::cos(a);
    m(i, 2) = std::sin(a);
  }
  return m;
}

}  // namespace

common::Validation SwashplateParams::validate() const {
  using common::ParamError;
  for (double a : actuator_azimuth_deg) {
    if (!std::isfinite(a)) return ParamError{"actuator_azimuth_deg", "must be finite"};
  }
  // Three equally spaced actuators give |det| = 3 sqrt(3) / 2; refuse a layout
  // below a tenth of that (two actuators within about 7 deg of each other).
  const double det = mixing(actuator_azimuth_deg).determinant();
  if (!(std::abs(det) > 0.1 * 1.5 * std::sqrt(3.0))) {
    return ParamError{"actuator_azimuth_deg", "the three actuators are too close together to hold the swashplate"};
  }
  if (!(pitch_per_m_radpm > 0.0 && std::isfinite(pitch_per_m_radpm))) {
    return ParamError{"pitch_per_m", "must be > 0 (blade pitch per metre of swashplate height)"};
  }
  if (!(std::abs(phase_deg) <= 90.0)) return ParamError{"phase_deg", "must be in [-90, 90]"};
  return {};
}

Swashplate::Swashplate(const SwashplateParams& p)
    : p_(p),
      to_h_(mixing(p.actuator_azimuth_deg)),
      to_c_(to_h_.inverse()),
      cos_g_(std::cos(p.phase_deg * kDeg)),
      sin_g_(std::sin(p.phase_deg * kDeg)) {}

std::array<double, 3> Swashplate::extensions(const CyclicPitch& s) const noexcept {
  const double k = p_.pitch_per_m_radpm;
  const Eigen::Vector3d h = to_h_ * Eigen::Vector3d(s.theta0_rad / k, s.theta1c_rad / k, s.theta1s_rad / k);
  return {h(0), h(1), h(2)};
}

CyclicPitch Swashplate::blade_pitch(const std::array<double, 3>& h_m) const noexcept {
  const Eigen::Vector3d c = to_c_ * Eigen::Vector3d(h_m[0], h_m[1], h_m[2]);
  const double k = p_.pitch_per_m_radpm;
  return {k * c(0), k * (c(1) * cos_g_ + c(2) * sin_g_), k * (c(2) * cos_g_ - c(1) * sin_g_)};
}

}  // namespace hsim::control_system
