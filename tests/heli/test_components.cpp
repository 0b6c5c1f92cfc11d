// The helicopter model's components, each alone against its closed form:
// the main rotor (blade-element thrust in hover against blade-element
// momentum theory, Pitt-Peters' momentum balance), the tail rotor (Bailey's
// hover thrust with momentum inflow), the airframe (finite-span tailplane,
// fuselage drag areas, the vortex cylinder's downwash) and the engines with
// their governor (the PI law, the shared demand, the power limit, the
// anti-windup).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "heli/airfoil.hpp"
#include "heli/airframe.hpp"
#include "heli/engines.hpp"
#include "heli/main_rotor.hpp"
#include "heli/tail_rotor.hpp"

namespace hsim::heli {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kRho = 1.225;

// ------------------------------------------------------------ tail rotor

TailRotor bailey_rotor() {
  TailRotor t;
  t.radius_m = 2.0;
  t.solidity = 0.19;
  t.lift_slope_prad = 5.73;
  t.twist_rad = -8.0 * kPi / 180.0;
  t.tip_loss_factor = 0.97;
  t.profile_drag_coefficient = 0.01;
  t.speed_ratio = 4.6;
  t.inflow_time_constant_s = 0.04;
  return t;
}

// The steady hover inflow, reached through the component's own lag.
TailRotorLoads settle(const TailRotorModel& tr, TailRotorInput in) {
  TailRotorLoads l;
  for (int i = 0; i < 2000; ++i) {
    l = tr.loads(in);
    in.inflow += l.inflow_rate * tr.params().inflow_time_constant_s * 0.5;
  }
  return tr.loads(in);
}

TEST(TailRotorComponent, HoverThrustIsBaileysWithMomentumInflow) {
  // Bailey (NACA Report 716) in hover (mu = 0): C_T = sigma a / 2 (-B^2 / 2 nu
  // + B^3 / 3 theta_0 + B^4 / 4 theta_tw), theta_0 at the root; momentum
  // theory in hover: C_T = 2 nu^2. Together a quadratic in nu with the
  // closed-form root below; power C_P = C_T nu + sigma C_d0 / 8.
  const TailRotor p = bailey_rotor();
  const TailRotorModel tr(p, 1);
  TailRotorInput in;
  in.main_rotor_speed_radps = 22.0;
  in.collective_rad = 10.0 * kPi / 180.0;
  in.density_kgpm3 = kRho;
  in.inflow = 0.05;
  const TailRotorLoads l = settle(tr, in);
  const double b = p.tip_loss_factor;
  const double k = p.solidity * p.lift_slope_prad / 2.0;
  const double c = b * b * b / 3.0 * (in.collective_rad - 0.75 * p.twist_rad) + b * b * b * b / 4.0 * p.twist_rad;
  const double h = k * b * b / 2.0;
  const double nu = (-h + std::sqrt(h * h + 8.0 * k * c)) / 4.0;
  const double ct = 2.0 * nu * nu;
  const double omega_r = p.speed_ratio * in.main_rotor_speed_radps * p.radius_m;
  const double norm = kRho * kPi * p.radius_m * p.radius_m * omega_r * omega_r;
  EXPECT_NEAR(l.thrust_N, ct * norm, 1e-6 * ct * norm);
  EXPECT_NEAR(l.power_W, (ct * nu + p.solidity * p.profile_drag_coefficient / 8.0) * norm * omega_r, 1e-6 * l.power_W);
  EXPECT_NEAR(l.torque_Nm, l.power_W / (p.speed_ratio * in.main_rotor_speed_radps), 1e-9 * l.torque_Nm);
  EXPECT_NEAR(l.inflow_rate, 0.0, 1e-9);
  // Thrust to the right (+y) for a counter-clockwise main rotor.
  EXPECT_NEAR(l.force_body_N.y(), l.thrust_N, 1e-9 * l.thrust_N);
  EXPECT_DOUBLE_EQ(l.force_body_N.x(), 0.0);
}

TEST(TailRotorComponent, ThrustDirectionFollowsTheMainRotorsSenseAndTheCant) {
  TailRotor p = bailey_rotor();
  p.cant_rad = 20.0 * kPi / 180.0;
  const TailRotorModel ccw(p, 1), cw(p, -1);
  EXPECT_NEAR(ccw.thrust_direction_body().y(), std::cos(p.cant_rad), 1e-15);
  EXPECT_NEAR(cw.thrust_direction_body().y(), -std::cos(p.cant_rad), 1e-15);
  EXPECT_NEAR(ccw.thrust_direction_body().z(), -std::sin(p.cant_rad), 1e-15);  // canted up: lift
}

TEST(TailRotorComponent, ABrokenDriveGivesNothingAndTheInflowDiesAway) {
  const TailRotor p = bailey_rotor();
  const TailRotorModel tr(p, 1);
  TailRotorInput in;
  in.main_rotor_speed_radps = 22.0;
  in.collective_rad = 0.2;
  in.density_kgpm3 = kRho;
  in.inflow = 0.06;
  in.drive_failed = true;
  const TailRotorLoads l = tr.loads(in);
  EXPECT_EQ(l.thrust_N, 0.0);
  EXPECT_EQ(l.torque_Nm, 0.0);
  EXPECT_EQ(l.force_body_N.norm(), 0.0);
  EXPECT_DOUBLE_EQ(l.inflow_rate, -0.06 / p.inflow_time_constant_s);
}

// ------------------------------------------------------------ engines

Engines three_engines() {
  Engines e;
  e.count = 3;
  e.max_power_W = 3.0e6;
  e.time_constant_s = 0.5;
  e.governor_kp_Nmsprad = 2.0e5;
  e.governor_ki_Nmprad = 4.0e5;
  return e;
}

TEST(EnginesComponent, TheGovernorsPiDemandIsSharedByTheEnginesThatWork) {
  const Engines p = three_engines();
  EngineInput in;
  in.omega_nominal_radps = 22.0;
  in.rotor_speed_radps = 21.9;
  in.governor_integral_rad = 0.3;
  in.torque_Nm = {30e3, 31e3, 29e3, 0.0};
  const EngineOutput o = engines(p, in);
  const double cmd = p.governor_kp_Nmsprad * 0.1 + p.governor_ki_Nmprad * 0.3;  // PI on the speed error
  EXPECT_NEAR(o.governor_command_Nm, cmd, 1e-6);
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_NEAR(o.torque_rate_Nmps[k], (cmd / 3.0 - in.torque_Nm[k]) / p.time_constant_s, 1e-6);
  }
  EXPECT_EQ(o.torque_rate_Nmps[3], 0.0);  // an engine the aircraft does not have
  EXPECT_DOUBLE_EQ(o.delivered_torque_Nm, 90e3);
  EXPECT_NEAR(o.governor_integral_rate, 0.1, 1e-12);

  in.failed = 0b010;  // engine 2: runs down towards zero, the other two take its share
  const EngineOutput f = engines(p, in);
  EXPECT_NEAR(f.torque_rate_Nmps[1], -in.torque_Nm[1] / p.time_constant_s, 1e-9);
  EXPECT_NEAR(f.torque_rate_Nmps[0], (cmd / 2.0 - in.torque_Nm[0]) / p.time_constant_s, 1e-6);
}

TEST(EnginesComponent, EachEngineIsLimitedByItsPowerAndTheIntegratorHoldsWhileSaturated) {
  const Engines p = three_engines();
  EngineInput in;
  in.omega_nominal_radps = 22.0;
  in.rotor_speed_radps = 20.0;  // drooping: a large demand
  in.governor_integral_rad = 5.0;
  const EngineOutput o = engines(p, in);
  const double q_max = p.max_power_W / in.rotor_speed_radps;
  ASSERT_GT(o.governor_command_Nm / 3.0, q_max);
  EXPECT_NEAR(o.torque_rate_Nmps[0], q_max / p.time_constant_s, 1e-6);
  EXPECT_EQ(o.governor_integral_rate, 0.0);  // anti-windup
  in.failed = 0b111;                         // autorotation: nothing works, nothing winds up
  const EngineOutput none = engines(p, in);
  EXPECT_EQ(none.governor_integral_rate, 0.0);
  EXPECT_EQ(none.torque_rate_Nmps[0], 0.0);
}

// ------------------------------------------------------------ airframe

Params bare_airframe() {
  Params p;
  p.main_rotor.radius_m = 9.4;
  p.main_rotor.hub_position_body_m = Vec3(0.0, 0.0, -2.0);
  return p;
}

TEST(AirframeComponent, TheTailplaneLiftsAsAFiniteSpanNaca0012) {
  // L = q S AR / (AR + 2) c_l(alpha), D = q S c_d(alpha), with the section's
  // own table, at the surface's incidence in a level air stream.
  Params p = bare_airframe();
  p.horizontal_stabilizer.position_body_m = Vec3(-10.0, 0.0, -1.0);
  p.horizontal_stabilizer.area_m2 = 2.6;
  p.horizontal_stabilizer.aspect_ratio = 4.0;
  p.horizontal_stabilizer.incidence_rad = 4.0 * kPi / 180.0;
  const AirframeModel af(p, Eigen::Matrix3d::Identity());
  AirframeInput in;
  in.v_air_body_mps = Vec3(50.0, 0.0, 0.0);
  in.density_kgpm3 = kRho;
  const AirframeLoads l = af.loads(in);
  const double q = 0.5 * kRho * 50.0 * 50.0;
  const SectionCoefficients c = naca0012(p.horizontal_stabilizer.incidence_rad);
  EXPECT_NEAR(-l.f_hs.z(), q * 2.6 * 4.0 / 6.0 * c.lift, 1e-9 * q);
  EXPECT_NEAR(-l.f_hs.x(), q * 2.6 * c.drag, 1e-9 * q);
  EXPECT_NEAR(l.hs_alpha_rad, p.horizontal_stabilizer.incidence_rad, 1e-15);
  EXPECT_EQ(l.f_vs.norm(), 0.0);   // no fin
  EXPECT_EQ(l.f_fus.norm(), 0.0);  // no drag areas
}

TEST(AirframeComponent, FuselageDragIsItsDragAreasTimesTheDynamicPressureVector) {
  Params p = bare_airframe();
  p.fuselage.drag_area_x_m2 = 2.0;
  p.fuselage.drag_area_y_m2 = 15.0;
  p.fuselage.drag_area_z_m2 = 25.0;
  const AirframeModel af(p, Eigen::Matrix3d::Identity());
  AirframeInput in;
  in.v_air_body_mps = Vec3(30.0, 4.0, -3.0);
  in.density_kgpm3 = kRho;
  const AirframeLoads l = af.loads(in);
  const Vec3 v = in.v_air_body_mps;
  const double h = 0.5 * kRho * v.norm();
  EXPECT_NEAR(l.f_fus.x(), -h * 2.0 * v.x(), 1e-9);
  EXPECT_NEAR(l.f_fus.y(), -h * 15.0 * v.y(), 1e-9);
  EXPECT_NEAR(l.f_fus.z(), -h * 25.0 * v.z(), 1e-9);
}

TEST(AirframeComponent, UnderTheDiscTheTailplaneSeesTheVortexCylindersDownwash) {
  // A tailplane 3 m under the hub, inside the disc, in hover: the wake's
  // axial induced velocity at s = 3 m downstream of a semi-infinite vortex
  // cylinder, v_i (1 + s / sqrt(s^2 + R^2)); outside the disc, none.
  Params p = bare_airframe();
  p.horizontal_stabilizer.position_body_m = p.main_rotor.hub_position_body_m + Vec3(-2.0, 0.0, 3.0);
  p.horizontal_stabilizer.area_m2 = 2.6;
  p.horizontal_stabilizer.main_rotor_wake_factor = 1.0;
  const AirframeModel af(p, Eigen::Matrix3d::Identity());
  AirframeInput in;
  in.density_kgpm3 = kRho;
  in.wake.inflow = in.wake.inflow_at_disc = 0.05;
  in.wake.tip_speed_mps = 205.0;
  in.wake.blade_force_rotor_N = Vec3(0.0, 0.0, -140e3);  // thrust up (rotor frame z down)
  in.wake.thrust_N = 140e3;
  const AirframeLoads l = af.loads(in);
  const double v_i = 0.05 * 205.0, s = 3.0, r = 9.4;
  EXPECT_NEAR(l.hs_downwash_mps, v_i * (1.0 + s / std::sqrt(s * s + r * r)), 1e-9);
  EXPECT_DOUBLE_EQ(l.hs_in_wake, 1.0);
  EXPECT_GT(l.f_hs.z(), 0.0);  // pushed down by the downwash

  Params out = p;
  out.horizontal_stabilizer.position_body_m = p.main_rotor.hub_position_body_m + Vec3(-10.75, 0.0, 1.0);
  const AirframeLoads none = AirframeModel(out, Eigen::Matrix3d::Identity()).loads(in);
  EXPECT_EQ(none.hs_downwash_mps, 0.0);
  EXPECT_EQ(none.hs_in_wake, 0.0);
}

// ------------------------------------------------------------ main rotor

MainRotor bemt_rotor() {
  MainRotor m;
  m.blade_count = 5;
  m.radius_m = 9.4;
  m.chord_m = 0.6;
  m.root_cutout_m = 0.0;
  m.hinge_offset_m = 0.0;
  m.twist_rad = 0.0;
  m.omega_nominal_radps = 22.0;
  m.stations = 24;
  m.tip_loss_factor = 1.0;
  m.induced_power_factor = 1.0;
  m.ground_effect = false;
  m.blade_mass_kg = 150.0;
  m.blade_first_moment_kgm = 150.0 * 9.4 / 2.0;
  m.blade_flap_inertia_kgm2 = 150.0 * 9.4 * 9.4 / 3.0;
  m.drivetrain_inertia_kgm2 = 5000.0;
  return m;
}

struct Hover {
  RotorKinematics kin;
  RotorLoads loads;
};

Hover hover(const MainRotor& m, double theta0_rad, double inflow, double theta1s_rad = 0.0) {
  const MainRotorModel rotor(m);
  RotorState x;
  x.speed_radps = m.omega_nominal_radps;
  x.inflow = {inflow, 0.0, 0.0};
  BodyMotion body;
  body.gravity_body_mps2 = Vec3(0.0, 0.0, 9.80665);
  Hover h;
  h.kin = rotor.kinematics(x, body, 1e9);
  BladeAngles ctl;
  ctl.theta0_rad = theta0_rad;
  ctl.theta1s_rad = theta1s_rad;
  rotor.loads(x, ctl, body, h.kin, kRho, nullptr, h.loads);
  return h;
}

TEST(MainRotorComponent, HoverThrustIsBladeElementMomentumTheorysForAnUntwistedBlade) {
  // Untwisted rectangular blade, root cutout x0 = 0.2, no tip loss, uniform
  // inflow lambda, rigid blades (no flap): C_T = sigma a / 2 (theta / 3
  // (1 - x0^3) - lambda / 2 (1 - x0^2)) (Johnson, Helicopter Theory, 2.4;
  // Leishman 3.3, with the root cutout), a the section's slope over the
  // attached range, 0.4316 at 4.04 deg (Ladson, NASA TM-4074: 0.107 per deg). At 10 deg and lambda 0.04 every element
  // is attached (-1 to 7.7 deg), where the small-angle theory holds; 24 midpoint stations, the exact inflow angle and
  // the tabulated section with its drag: within 2 %.
  MainRotor m = bemt_rotor();
  const double x0 = 0.2;
  m.root_cutout_m = x0 * m.radius_m;
  const double theta = 10.0 * kPi / 180.0, lambda = 0.04;
  const Hover h = hover(m, theta, lambda);
  const double a4 = 4.04 * kPi / 180.0;
  const double a = naca0012(a4).lift / a4;
  const double sigma = m.blade_count * m.chord_m / (kPi * m.radius_m);
  const double omega_r = m.omega_nominal_radps * m.radius_m;
  const double norm = kRho * kPi * m.radius_m * m.radius_m * omega_r * omega_r;
  const double ct = sigma * a / 2.0 * (theta / 3.0 * (1.0 - x0 * x0 * x0) - lambda / 2.0 * (1.0 - x0 * x0));
  EXPECT_NEAR(h.loads.thrust / norm, ct, 0.02 * ct);
  // Axisymmetric: no first-harmonic thrust moments, a drag torque.
  EXPECT_NEAR(h.loads.mom_s / norm, 0.0, 1e-9 * ct);
  EXPECT_NEAR(h.loads.mom_c / norm, 0.0, 1e-9 * ct);
  EXPECT_GT(h.loads.torque_aero, 0.0);
}

TEST(MainRotorComponent, PittPetersInflowIsAtRestAtMomentumTheorysHoverInflow) {
  // In hover Pitt-Peters' uniform state is steady where C_T = 2 lambda^2
  // (momentum theory), rises below it and falls above it.
  const MainRotor m = bemt_rotor();
  const double theta = 8.0 * kPi / 180.0;
  const double omega_r = m.omega_nominal_radps * m.radius_m;
  const double norm = kRho * kPi * m.radius_m * m.radius_m * omega_r * omega_r;
  double lo = 0.01, hi = 0.2;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (hover(m, theta, mid).loads.inflow_rate[0] > 0.0 ? lo : hi) = mid;
  }
  const double lambda = 0.5 * (lo + hi);
  const double ct = hover(m, theta, lambda).loads.thrust / norm;
  EXPECT_NEAR(lambda, std::sqrt(ct / 2.0), 1e-9);
  EXPECT_GT(hover(m, theta, 0.8 * lambda).loads.inflow_rate[0], 0.0);
  EXPECT_LT(hover(m, theta, 1.2 * lambda).loads.inflow_rate[0], 0.0);
}

TEST(MainRotorComponent, SineCyclicLiftsTheAdvancingSide) {
  // theta = theta0 + theta1s sin psi: more lift at psi = 90 deg (the
  // advancing side), a positive first sine moment of thrust.
  const MainRotor m = bemt_rotor();
  const Hover h = hover(m, 8.0 * kPi / 180.0, 0.06, 2.0 * kPi / 180.0);
  EXPECT_GT(h.loads.mom_s, 0.0);
  EXPECT_NEAR(h.loads.mom_c, 0.0, 1e-3 * h.loads.mom_s);
}

}  // namespace
}  // namespace hsim::heli
