#pragma once
// Parameters of the blade-resolved helicopter model (hsim::heli::Model).
// Loaded once (config/aircraft/*.toml through hsim::config::load_aircraft)
// and validated by validate(); const afterwards. SI units, unit in every
// name. Frames as in common/frames.hpp: body FRD with the origin at the
// aircraft CG (rotor included).
#include <array>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include "common/param_error.hpp"

namespace hsim::heli {

using Vec3 = Eigen::Vector3d;

// Compile-time maximums, so that State is fixed-size.
inline constexpr int kMaxBlades = 8;
inline constexpr int kMaxStations = 24;
inline constexpr int kMaxEngines = 4;

// Normalised inceptor positions. Sign conventions (the rigging maps them to
// blade angles): cyclic forward and right positive, pedal right positive,
// each in [-1, 1]; collective up positive, in [0, 1].
struct PilotControls {
  double long_cyclic = 0.0;  // +1 full forward
  double lat_cyclic = 0.0;   // +1 full right
  double collective = 0.5;   // 0 full down, 1 full up
  double pedal = 0.0;        // +1 full right pedal
};

// Blade-angle commands. Main-rotor blade pitch at 0.75 R:
//   theta(psi) = theta0 + theta1c cos(psi) + theta1s sin(psi)
// with the blade azimuth psi measured from the tail boom (psi = 0 aft) in
// the direction of rotation (so psi = 90 deg is the advancing side, for
// either sense of rotation). Tail-rotor collective: positive increases
// thrust in the anti-torque direction.
struct BladeAngles {
  double theta0_rad = 0.0;
  double theta1c_rad = 0.0;
  double theta1s_rad = 0.0;
  double tail_collective_rad = 0.0;
};

// Linear maps from normalised inceptors to blade angles: each axis is given
// by the blade angle at its two ends.
struct Rigging {
  double collective_low_rad = 0.0;    // theta0 at collective 0
  double collective_high_rad = 0.0;   // theta0 at collective 1
  double long_cyclic_aft_rad = 0.0;   // theta1s at long_cyclic -1 (full aft)
  double long_cyclic_fwd_rad = 0.0;   // theta1s at long_cyclic +1 (full forward)
  double lat_cyclic_left_rad = 0.0;   // theta1c at lat_cyclic -1 (full left)
  double lat_cyclic_right_rad = 0.0;  // theta1c at lat_cyclic +1 (full right)
  double pedal_left_rad = 0.0;        // tail collective at pedal -1
  double pedal_right_rad = 0.0;       // tail collective at pedal +1
};

// Blade angles for inceptor positions (inputs are clamped to their ranges).
BladeAngles blade_angles(const Rigging& rig, const PilotControls& pilot) noexcept;
// The inverse map (positions may fall outside the ranges when the angles do).
PilotControls pilot_controls(const Rigging& rig, const BladeAngles& angles) noexcept;

struct Fuselage {
  double mass_kg = 0.0;                                   // whole aircraft, rotor blades included
  double ixx_kgm2 = 0.0, iyy_kgm2 = 0.0, izz_kgm2 = 0.0;  // about the CG, body axes, whole aircraft
  double ixz_kgm2 = 0.0;  // product of inertia, I_xz = sum m x z (positive: nose-down principal axis)
  // Drag areas D/q (m^2) for flow along body x, y and z; the force on the
  // fuselage is F = -q_dyn_vector * f at aero_reference_body_m.
  double drag_area_x_m2 = 0.0, drag_area_y_m2 = 0.0, drag_area_z_m2 = 0.0;
  Vec3 aero_reference_body_m = Vec3::Zero();
  // Fraction of the main-rotor wake velocity that the fuselage sees in
  // hover (download); washed off linearly with wake skew (0 = no download).
  double wake_download_factor = 0.0;
};

struct MainRotor {
  int blade_count = 0;
  double radius_m = 0.0;
  double chord_m = 0.0;
  double root_cutout_m = 0.0;   // aerodynamic root: no lift inboard of this radius
  double hinge_offset_m = 0.0;  // coincident flap/lag (spherical) hinge, from the shaft
  double twist_rad = 0.0;       // linear twist, tip minus centre (theta(r) = theta_75 + tw (r/R - 0.75))
  double omega_nominal_radps = 0.0;
  int rotation = 1;                 // +1 counter-clockwise seen from above, -1 clockwise
  double shaft_tilt_fwd_rad = 0.0;  // shaft tilted forward (thrust vector tilts forward)
  Vec3 hub_position_body_m = Vec3::Zero();
  int stations = 4;               // blade-element stations per blade (equal span)
  double tip_loss_factor = 0.97;  // B: no lift outboard of B R (Wheatley / Bailey tip loss)
  double drag_increment = 0.0;    // added to the section drag coefficient (roughness, compressibility)
  // Induced power factor kappa: the blade elements see kappa times the
  // Pitt-Peters uniform inflow, for the radial non-uniformity that a 3-state
  // model cannot represent (1 = none; 1.1-1.2 typical, Johnson 1980).
  double induced_power_factor = 1.0;
  double blade_mass_kg = 0.0;
  double blade_first_moment_kgm = 0.0;   // about the hinge; uniform blade: m (R - e) / 2
  double blade_flap_inertia_kgm2 = 0.0;  // about the hinge; uniform blade: m (R - e)^2 / 3
  double flap_spring_Nmprad = 0.0;
  double lag_spring_Nmprad = 0.0;
  double lag_damper_Nmsprad = 0.0;
  double delta3_rad = 0.0;               // pitch-flap coupling: theta -= tan(delta3) beta
  double drivetrain_inertia_kgm2 = 0.0;  // hub, transmission and engines referred to the rotor (blades excluded)
  bool ground_effect = true;
};

struct TailRotor {
  double radius_m = 0.0;
  double solidity = 0.0;
  double lift_slope_prad = 5.73;
  double twist_rad = 0.0;
  double tip_loss_factor = 0.97;
  double profile_drag_coefficient = 0.01;
  double speed_ratio = 0.0;  // tail-rotor speed / main-rotor speed
  Vec3 position_body_m = Vec3::Zero();
  double cant_rad = 0.0;  // thrust axis tilted up from the lateral axis
  double inflow_time_constant_s = 0.05;
  int blade_count = 4;  // drawn by a viewer; the model is a disc (momentum theory)
};

struct Surface {
  Vec3 position_body_m = Vec3::Zero();
  double area_m2 = 0.0;
  double aspect_ratio = 4.0;
  double incidence_rad = 0.0;  // horizontal: leading edge up positive; vertical: leading edge to the left positive
  // The main rotor's wake on this surface (horizontal stabilizer only): 0
  // none; 1 the vortex-cylinder downwash (src/airframe.cpp) wherever the
  // skewed wake covers the surface. In [0, 2].
  double main_rotor_wake_factor = 0.0;
};

struct Engines {
  int count = 0;
  double max_power_W = 0.0;          // per engine, at the output shaft
  double time_constant_s = 0.0;      // first-order torque lag
  double governor_kp_Nmsprad = 0.0;  // total torque per rad/s of rotor-speed error
  double governor_ki_Nmprad = 0.0;   // total torque per rad of integrated error
};

struct GearPoint {
  std::string name;
  Vec3 position_body_m = Vec3::Zero();
};

// Where the pilot looks from: the viewer's cockpit eye point (the model
// does not use it).
struct Cockpit {
  Vec3 pilot_eye_body_m = Vec3::Zero();
};

struct Params {
  std::string name;
  Fuselage fuselage;
  Cockpit cockpit;
  MainRotor main_rotor;
  TailRotor tail_rotor;
  Surface horizontal_stabilizer;
  Surface vertical_stabilizer;
  Engines engines;
  Rigging rigging;
  std::vector<GearPoint> landing_gear;
};

// Why a parameter set is physically inconsistent; key is the dotted TOML key.
using common::ParamError;
common::Validation validate(const Params& p);

}  // namespace hsim::heli
