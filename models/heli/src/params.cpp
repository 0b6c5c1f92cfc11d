#include "heli/params.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include <Eigen/Eigenvalues>

namespace hsim::heli {
namespace {
double lerp_pm1(double lo, double hi, double x) { return 0.5 * (lo + hi) + 0.5 * (hi - lo) * std::clamp(x, -1.0, 1.0); }
double unlerp_pm1(double lo, double hi, double v) { return hi == lo ? 0.0 : (2.0 * v - (lo + hi)) / (hi - lo); }
bool finite3(const Vec3& v) { return v.allFinite(); }
std::string num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}
}  // namespace

BladeAngles blade_angles(const Rigging& r, const PilotControls& p) noexcept {
  BladeAngles a;
  a.theta0_rad =
      r.collective_low_rad + (r.collective_high_rad - r.collective_low_rad) * std::clamp(p.collective, 0.0, 1.0);
  a.theta1s_rad = lerp_pm1(r.long_cyclic_aft_rad, r.long_cyclic_fwd_rad, p.long_cyclic);
  a.theta1c_rad = lerp_pm1(r.lat_cyclic_left_rad, r.lat_cyclic_right_rad, p.lat_cyclic);
  a.tail_collective_rad = lerp_pm1(r.pedal_left_rad, r.pedal_right_rad, p.pedal);
  return a;
}

PilotControls pilot_controls(const Rigging& r, const BladeAngles& a) noexcept {
  PilotControls p;
  const double span = r.collective_high_rad - r.collective_low_rad;
  p.collective = span == 0.0 ? 0.0 : (a.theta0_rad - r.collective_low_rad) / span;
  p.long_cyclic = unlerp_pm1(r.long_cyclic_aft_rad, r.long_cyclic_fwd_rad, a.theta1s_rad);
  p.lat_cyclic = unlerp_pm1(r.lat_cyclic_left_rad, r.lat_cyclic_right_rad, a.theta1c_rad);
  p.pedal = unlerp_pm1(r.pedal_left_rad, r.pedal_right_rad, a.tail_collective_rad);
  return p;
}

common::Validation validate(const Params& p) {
  const auto bad = [](std::string key, std::string why) {
    return std::optional<ParamError>(ParamError{std::move(key), std::move(why)});
  };
  const Fuselage& f = p.fuselage;
  const MainRotor& m = p.main_rotor;
  const TailRotor& t = p.tail_rotor;
  if (!(f.mass_kg > 0)) return bad("fuselage.mass_kg", "must be > 0");
  if (!(f.ixx_kgm2 > 0)) return bad("fuselage.ixx_kgm2", "must be > 0 (non-positive inertia)");
  if (!(f.iyy_kgm2 > 0)) return bad("fuselage.iyy_kgm2", "must be > 0 (non-positive inertia)");
  if (!(f.izz_kgm2 > 0)) return bad("fuselage.izz_kgm2", "must be > 0 (non-positive inertia)");
  if (!(f.ixz_kgm2 * f.ixz_kgm2 < f.ixx_kgm2 * f.izz_kgm2))
    return bad("fuselage.ixz_kgm2", "Ixz^2 must be below Ixx Izz (the inertia tensor must be positive definite)");
  // Triangle inequalities of a physical inertia tensor (principal moments).
  {
    Eigen::Matrix3d in;
    in << f.ixx_kgm2, 0, -f.ixz_kgm2, 0, f.iyy_kgm2, 0, -f.ixz_kgm2, 0, f.izz_kgm2;
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(in);
    const Eigen::Vector3d ev = es.eigenvalues();
    if (ev(0) + ev(1) < ev(2) * (1 - 1e-9) || ev(0) + ev(2) < ev(1) * (1 - 1e-9) || ev(1) + ev(2) < ev(0) * (1 - 1e-9))
      return bad("fuselage.izz_kgm2",
                 "principal moments violate the triangle inequality (no real mass distribution has them)");
  }
  if (f.drag_area_x_m2 < 0 || f.drag_area_y_m2 < 0 || f.drag_area_z_m2 < 0)
    return bad("fuselage.drag_area_x_m2", "drag areas must be >= 0");
  if (f.wake_download_factor < 0 || f.wake_download_factor > 2)
    return bad("fuselage.wake_download_factor", "must be in [0, 2]");

  if (m.blade_count < 2 || m.blade_count > kMaxBlades)
    return bad("main_rotor.blade_count", "must be in [2, " + std::to_string(kMaxBlades) + "]");
  if (!(m.radius_m > 0)) return bad("main_rotor.radius_m", "must be > 0");
  if (!(m.chord_m > 0)) return bad("main_rotor.chord_m", "must be > 0");
  if (m.chord_m * m.blade_count > std::numbers::pi * m.radius_m)
    return bad("main_rotor.chord_m", "solidity N c / (pi R) above 1: the blades would overlap");
  if (!(m.hinge_offset_m >= 0) || m.hinge_offset_m >= 0.3 * m.radius_m)
    return bad("main_rotor.hinge_offset_m",
               "must be in [0, 0.3 R) (got " + num(m.hinge_offset_m) + " m for R " + num(m.radius_m) + " m)");
  if (!(m.root_cutout_m >= m.hinge_offset_m) || m.root_cutout_m >= m.radius_m)
    return bad("main_rotor.root_cutout_m", "root cutout must lie between the hinge and the tip (got " +
                                               num(m.root_cutout_m) + " m, hinge " + num(m.hinge_offset_m) +
                                               " m, radius " + num(m.radius_m) + " m)");
  if (std::fabs(m.twist_rad) > 0.6) return bad("main_rotor.twist_deg", "|twist| above 35 deg");
  if (!(m.omega_nominal_radps > 0)) return bad("main_rotor.omega_nominal_radps", "must be > 0");
  if (m.omega_nominal_radps * m.radius_m > 300)
    return bad("main_rotor.omega_nominal_radps", "tip speed above 300 m/s (supersonic tip)");
  if (m.rotation != 1 && m.rotation != -1) return bad("main_rotor.rotation", "must be counterclockwise or clockwise");
  if (std::fabs(m.shaft_tilt_fwd_rad) > 0.35) return bad("main_rotor.shaft_tilt_fwd_deg", "|shaft tilt| above 20 deg");
  if (!finite3(m.hub_position_body_m)) return bad("main_rotor.hub_position_body_m", "must be finite");
  if (m.stations < 1 || m.stations > kMaxStations)
    return bad("main_rotor.stations", "must be in [1, " + std::to_string(kMaxStations) + "]");
  if (!(m.tip_loss_factor > 0.8 && m.tip_loss_factor <= 1.0))
    return bad("main_rotor.tip_loss_factor", "must be in (0.8, 1]");
  if (m.drag_increment < 0 || m.drag_increment > 0.1) return bad("main_rotor.drag_increment", "must be in [0, 0.1]");
  if (!(m.induced_power_factor >= 1.0 && m.induced_power_factor <= 1.5))
    return bad("main_rotor.induced_power_factor", "must be in [1, 1.5]");
  if (!(m.blade_mass_kg > 0)) return bad("main_rotor.blade_mass_kg", "must be > 0");
  const double span = m.radius_m - m.hinge_offset_m;
  if (!(m.blade_first_moment_kgm > 0) || m.blade_first_moment_kgm > m.blade_mass_kg * span)
    return bad("main_rotor.blade_first_moment_kgm", "must be in (0, m (R - e)] (the blade CG must lie on the blade)");
  const double s = m.blade_first_moment_kgm, i = m.blade_flap_inertia_kgm2;
  if (!(i > 0) || i > m.blade_mass_kg * span * span || i * m.blade_mass_kg < s * s * (1 - 1e-9))
    return bad("main_rotor.blade_flap_inertia_kgm2", "must satisfy S^2 / m <= I <= m (R - e)^2 (got I " + num(i) +
                                                         ", S " + num(s) + ", m " + num(m.blade_mass_kg) + ")");
  if (m.flap_spring_Nmprad < 0) return bad("main_rotor.flap_spring_Nmprad", "must be >= 0");
  if (m.lag_spring_Nmprad < 0) return bad("main_rotor.lag_spring_Nmprad", "must be >= 0");
  if (m.lag_damper_Nmsprad < 0) return bad("main_rotor.lag_damper_Nmsprad", "must be >= 0");
  if (std::fabs(m.delta3_rad) > 1.2) return bad("main_rotor.delta3_deg", "|delta3| above 70 deg");
  if (!(m.drivetrain_inertia_kgm2 > 0)) return bad("main_rotor.drivetrain_inertia_kgm2", "must be > 0");
  if (p.fuselage.mass_kg <= m.blade_count * m.blade_mass_kg)
    return bad("main_rotor.blade_mass_kg", "the blades weigh more than the whole aircraft");

  if (!(t.radius_m > 0)) return bad("tail_rotor.radius_m", "must be > 0");
  if (!(t.solidity > 0 && t.solidity < 1)) return bad("tail_rotor.solidity", "must be in (0, 1)");
  if (!(t.lift_slope_prad > 0 && t.lift_slope_prad < 7.5))
    return bad("tail_rotor.lift_slope_prad", "must be in (0, 7.5)");
  if (!(t.tip_loss_factor > 0.8 && t.tip_loss_factor <= 1.0))
    return bad("tail_rotor.tip_loss_factor", "must be in (0.8, 1]");
  if (!(t.speed_ratio > 0)) return bad("tail_rotor.speed_ratio", "must be > 0");
  if (t.speed_ratio * m.omega_nominal_radps * t.radius_m > 300)
    return bad("tail_rotor.speed_ratio", "tail-rotor tip speed above 300 m/s");
  if (!(t.inflow_time_constant_s > 0)) return bad("tail_rotor.inflow_time_constant_s", "must be > 0");
  if (t.profile_drag_coefficient < 0) return bad("tail_rotor.profile_drag_coefficient", "must be >= 0");
  if (!(t.position_body_m.x() < 0))
    return bad("tail_rotor.position_body_m", "the tail rotor must be aft of the CG (x < 0)");
  {
    const double gap = std::hypot(t.position_body_m.x() - m.hub_position_body_m.x(),
                                  t.position_body_m.y() - m.hub_position_body_m.y());
    if (gap < m.radius_m - t.radius_m && std::fabs(t.position_body_m.z() - m.hub_position_body_m.z()) < t.radius_m)
      return bad("tail_rotor.position_body_m", "the tail rotor lies inside the main-rotor disc");
  }
  for (const auto* s2 : {&p.horizontal_stabilizer, &p.vertical_stabilizer}) {
    const std::string k = s2 == &p.horizontal_stabilizer ? "horizontal_stabilizer" : "vertical_stabilizer";
    if (s2->area_m2 < 0) return bad(k + ".area_m2", "must be >= 0");
    if (!(s2->aspect_ratio > 0)) return bad(k + ".aspect_ratio", "must be > 0");
    if (std::fabs(s2->incidence_rad) > 0.5) return bad(k + ".incidence_deg", "|incidence| above 28 deg");
    if (!(s2->main_rotor_wake_factor >= 0.0 && s2->main_rotor_wake_factor <= 2.0)) {
      return bad(k + ".main_rotor_wake_factor", "must be in [0, 2]");
    }
  }
  const Engines& e = p.engines;
  if (e.count < 1 || e.count > kMaxEngines)
    return bad("engines.count", "must be in [1, " + std::to_string(kMaxEngines) + "]");
  if (!(e.max_power_W > 0)) return bad("engines.max_power_kW", "must be > 0");
  if (!(e.time_constant_s > 0)) return bad("engines.time_constant_s", "must be > 0");
  if (e.governor_kp_Nmsprad < 0) return bad("engines.governor_kp_Nmsprad", "must be >= 0");
  if (e.governor_ki_Nmprad < 0) return bad("engines.governor_ki_Nmprad", "must be >= 0");

  const Rigging& r = p.rigging;
  if (!(r.collective_high_rad > r.collective_low_rad))
    return bad("rigging.collective_high_deg", "collective up must increase blade pitch");
  if (!(r.long_cyclic_fwd_rad < r.long_cyclic_aft_rad))
    return bad("rigging.long_cyclic_fwd_deg",
               "forward cyclic must lower theta1s (pitch minimum on the advancing side tilts the disc forward)");
  // Right cyclic tilts the disc right: flap down on the right side. The
  // right side is psi = 90 deg for a counter-clockwise rotor (theta1c < 0
  // lowers it after the 90 deg flap lag) and psi = 270 deg for a clockwise one.
  if (m.rotation == 1 ? !(r.lat_cyclic_right_rad < r.lat_cyclic_left_rad)
                      : !(r.lat_cyclic_right_rad > r.lat_cyclic_left_rad))
    return bad("rigging.lat_cyclic_right_deg",
               "right cyclic must tilt the disc right (sign depends on the sense of rotation)");
  // Right pedal yaws the nose right. A counter-clockwise rotor's torque turns
  // the nose right, so right pedal lowers anti-torque thrust; clockwise raises it.
  if (m.rotation == 1 ? !(r.pedal_right_rad < r.pedal_left_rad) : !(r.pedal_right_rad > r.pedal_left_rad))
    return bad("rigging.pedal_right_deg",
               "right pedal must yaw the nose right (sign depends on the main-rotor rotation)");
  for (std::size_t g = 0; g < p.landing_gear.size(); ++g) {
    if (!finite3(p.landing_gear[g].position_body_m))
      return bad("landing_gear[" + std::to_string(g) + "].position_body_m", "must be finite");
    if (p.landing_gear[g].position_body_m.z() <= 0)
      return bad("landing_gear[" + std::to_string(g) + "].position_body_m",
                 "a wheel must lie below the CG (z > 0, body FRD)");
  }
  return std::nullopt;
}

}  // namespace hsim::heli
