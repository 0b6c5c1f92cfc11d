#pragma once
// The airframe's own aerodynamics (one component of heli::Model, as JSBSim's
// FGAerodynamics is): the horizontal and vertical stabilizers (one NACA 0012
// point each, incidence, finite-span factor AR / (AR + 2) on lift), the main
// rotor's wake on the tailplane (a skewed vortex cylinder), and the
// fuselage's drag areas with the rotor's download in hover.
#include <Eigen/Core>

#include "heli/params.hpp"

namespace hsim::heli {

// What the airframe needs of the main rotor at one evaluation (rotor
// computation frame: counter-clockwise, z down along the shaft).
struct RotorWake {
  double inflow = 0.0;          // Pitt-Peters uniform inflow lambda0 (/ Omega R)
  double inflow_at_disc = 0.0;  // lambda0 with ground effect (the induced velocity is this times Omega R)
  double advance_ratio = 0.0;   // mu
  double climb_inflow = 0.0;    // mu_z: the hub's velocity along the shaft (/ Omega R), down positive
  double tip_speed_mps = 1.0;   // Omega R
  Vec3 hub_velocity_rotor_mps = Vec3::Zero();  // the hub through the air
  Vec3 blade_force_rotor_N = Vec3::Zero();     // the blades' aerodynamic force (the wake runs against it)
  double thrust_N = 0.0;
};

struct AirframeInput {
  Vec3 v_air_body_mps = Vec3::Zero();  // the CG relative to the hub's air
  Vec3 omega_body_radps = Vec3::Zero();
  double density_kgpm3 = 0.0;
  // Each part's own air less the hub's (an air field; zero in a uniform wind), body axes.
  Vec3 dw_fuselage_mps = Vec3::Zero(), dw_horizontal_mps = Vec3::Zero(), dw_vertical_mps = Vec3::Zero();
  RotorWake wake;
};

// Forces, body axes, at each part's position (the caller takes the moments).
struct AirframeLoads {
  Vec3 f_hs = Vec3::Zero(), f_vs = Vec3::Zero(), f_fus = Vec3::Zero();
  double hs_downwash_mps = 0.0;  // the main rotor's wake at the tailplane (0 outside it)
  double hs_in_wake = 0.0;       // how far inside the wake's edge (0 outside, 1 well inside)
  double hs_alpha_rad = 0.0;     // the tailplane's section angle of attack (0 when it has no air)
};

class AirframeModel {
 public:
  // `body_to_hub`: body axes to the rotor computation frame (shaft tilt and,
  // for a clockwise rotor, the mirror of y).
  AirframeModel(const Params& p, const Eigen::Matrix3d& body_to_hub) noexcept;

  AirframeLoads loads(const AirframeInput& in) const noexcept;

 private:
  Fuselage fuselage_;
  Surface hs_, vs_;
  double rotor_radius_m_ = 0.0;
  Vec3 hub_position_body_m_ = Vec3::Zero();
  Eigen::Matrix3d body_to_hub_ = Eigen::Matrix3d::Identity();
};

}  // namespace hsim::heli
