#pragma once
// The main rotor's swashplate, held by three actuators: from the blade pitch
// the rigging asks for to the three actuator extensions (the mixer), and from
// the extensions the actuators reached back to the blade pitch, the control
// phase angle rotating the cyclic on the way to the blades. So a rate or
// position limit of one actuator moves the plate in more than one axis, as
// it does on the aircraft.
//
// The plate's height at azimuth psi (the rotor azimuth convention of
// models/heli): z(psi) = c0 + c1 cos psi + c2 sin psi (m). Actuator i, at
// azimuth psi_i, holds it at h_i = z(psi_i). A blade at azimuth psi has the
// pitch theta(psi) = k z(psi + G): k the blade pitch per metre of plate
// height (the pitch horn), G the phase angle (its pitch link meets the plate
// G ahead of the blade). Hence
//   theta0 = k c0,  theta1c = k (c1 cos G + c2 sin G),  theta1s = k (c2 cos G - c1 sin G).
// The mixer puts the plate where the stick's cyclic points (c1 = theta1c*/k,
// c2 = theta1s*/k): with G = 0 the blades get the rigging's angles; a G of
// its own (a hingeless rotor's rigging) rotates the cyclic the blades see.
#include <array>

#include <Eigen/Core>

#include "common/param_error.hpp"

namespace hsim::control_system {

struct CyclicPitch {
  double theta0_rad = 0.0;
  double theta1c_rad = 0.0;
  double theta1s_rad = 0.0;
};

struct SwashplateParams {
  std::array<double, 3> actuator_azimuth_deg{0.0, 120.0, 240.0};
  double pitch_per_m_radpm = 1.0;  // k > 0
  double phase_deg = 0.0;          // G, in [-90, 90]
  // Empty if valid, else "key: what": three actuators far enough apart to
  // hold the plate (the mixing matrix well conditioned), k > 0, |G| <= 90.
  common::Validation validate() const;
};

class Swashplate {
 public:
  // `p` must be valid.
  explicit Swashplate(const SwashplateParams& p);
  // The actuator extensions (m) that put the plate where the stick asks.
  std::array<double, 3> extensions(const CyclicPitch& stick) const noexcept;
  // The blade pitch the extensions give (with the phase angle).
  CyclicPitch blade_pitch(const std::array<double, 3>& h_m) const noexcept;
  const SwashplateParams& params() const noexcept { return p_; }

 private:
  SwashplateParams p_;
  Eigen::Matrix3d to_h_;  // (c0, c1, c2) -> h
  Eigen::Matrix3d to_c_;  // its inverse
  double cos_g_ = 1.0, sin_g_ = 0.0;
};

}  // namespace hsim::control_system
