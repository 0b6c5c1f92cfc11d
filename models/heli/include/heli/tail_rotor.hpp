#pragma once
// The tail rotor (one component of heli::Model): a disc with Bailey's
// closed-form thrust coefficient and tip loss (NACA Report 716), induced
// inflow nu = C_T / (2 sqrt(mu^2 + lambda^2)) reached through a first-order
// lag, power = induced + climb + profile (sigma C_d0 / 8 (1 + 4.65 mu^2)),
// torque referred to the main shaft through the gear ratio by the caller.
#include "heli/params.hpp"

namespace hsim::heli {

struct TailRotorInput {
  Vec3 velocity_through_air_body_mps = Vec3::Zero();  // the tail rotor's hub relative to its own air, body axes
  double main_rotor_speed_radps = 0.0;
  double inflow = 0.0;          // the lagged induced inflow nu (/ Omega_tr R_tr)
  double collective_rad = 0.0;  // positive: more anti-torque thrust
  double density_kgpm3 = 0.0;
  bool drive_failed = false;  // the shaft is broken: no thrust, no torque
};

struct TailRotorLoads {
  Vec3 force_body_N = Vec3::Zero();
  double thrust_N = 0.0, torque_Nm = 0.0, power_W = 0.0;  // torque about the tail rotor's own shaft
  double inflow_rate = 0.0;                               // d nu / dt
};

class TailRotorModel {
 public:
  // `main_rotor_rotation`: +1 counter-clockwise seen from above (anti-torque
  // thrust to the right, +y), -1 clockwise.
  TailRotorModel(const TailRotor& p, int main_rotor_rotation) noexcept;

  TailRotorLoads loads(const TailRotorInput& in) const noexcept;

  // The anti-torque thrust's direction, body axes (tilted up by the cant).
  const Vec3& thrust_direction_body() const noexcept { return thrust_dir_body_; }
  const TailRotor& params() const noexcept { return p_; }

 private:
  TailRotor p_;
  Vec3 thrust_dir_body_ = Vec3::UnitY();
};

}  // namespace hsim::heli
