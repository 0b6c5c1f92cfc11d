#include "heli/model.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "atmosphere/isa.hpp"
#include "common/frames.hpp"
#include "heli/airfoil.hpp"

namespace hsim::heli {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kG = 9.80665;

// Layout of the integrated state as one fixed-size vector.
constexpr int kPos = 0, kVel = 3, kQuat = 6, kOmega = 10;
constexpr int kFlap = 13, kFlapRate = kFlap + kMaxBlades, kLag = kFlapRate + kMaxBlades, kLagRate = kLag + kMaxBlades;
constexpr int kInflow = kLagRate + kMaxBlades, kPsi = kInflow + 3, kOmegaR = kPsi + 1, kTail = kOmegaR + 1;
constexpr int kEngine = kTail + 1, kGov = kEngine + kMaxEngines, kDim = kGov + 1;
using Flat = Eigen::Matrix<double, kDim, 1>;

void pack(const State& s, Flat& v) noexcept {
  v.segment<3>(kPos) = s.body.position_ned_m;
  v.segment<3>(kVel) = s.body.velocity_ned_mps;
  v(kQuat) = s.body.q_world_body.w();
  v(kQuat + 1) = s.body.q_world_body.x();
  v(kQuat + 2) = s.body.q_world_body.y();
  v(kQuat + 3) = s.body.q_world_body.z();
  v.segment<3>(kOmega) = s.body.omega_body_radps;
  for (int k = 0; k < kMaxBlades; ++k) {
    const auto u = static_cast<std::size_t>(k);
    v(kFlap + k) = s.rotor.flap_rad[u];
    v(kFlapRate + k) = s.rotor.flap_rate_radps[u];
    v(kLag + k) = s.rotor.lag_rad[u];
    v(kLagRate + k) = s.rotor.lag_rate_radps[u];
  }
  for (int k = 0; k < 3; ++k) v(kInflow + k) = s.rotor.inflow[static_cast<std::size_t>(k)];
  v(kPsi) = s.rotor.azimuth_rad;
  v(kOmegaR) = s.rotor.speed_radps;
  v(kTail) = s.rotor.tail_inflow;
  for (int k = 0; k < kMaxEngines; ++k) v(kEngine + k) = s.rotor.engine_torque_Nm[static_cast<std::size_t>(k)];
  v(kGov) = s.rotor.governor_integral_rad;
}

void unpack(const Flat& v, State& s) noexcept {
  s.body.position_ned_m = v.segment<3>(kPos);
  s.body.velocity_ned_mps = v.segment<3>(kVel);
  s.body.q_world_body = frames::Quat(v(kQuat), v(kQuat + 1), v(kQuat + 2), v(kQuat + 3));
  const double n = s.body.q_world_body.norm();
  if (n > 0.0) s.body.q_world_body.coeffs() /= n;
  s.body.omega_body_radps = v.segment<3>(kOmega);
  for (int k = 0; k < kMaxBlades; ++k) {
    const auto u = static_cast<std::size_t>(k);
    s.rotor.flap_rad[u] = v(kFlap + k);
    s.rotor.flap_rate_radps[u] = v(kFlapRate + k);
    s.rotor.lag_rad[u] = v(kLag + k);
    s.rotor.lag_rate_radps[u] = v(kLagRate + k);
  }
  for (int k = 0; k < 3; ++k) s.rotor.inflow[static_cast<std::size_t>(k)] = v(kInflow + k);
  s.rotor.azimuth_rad = v(kPsi);
  s.rotor.speed_radps = v(kOmegaR);
  s.rotor.tail_inflow = v(kTail);
  for (int k = 0; k < kMaxEngines; ++k) s.rotor.engine_torque_Nm[static_cast<std::size_t>(k)] = v(kEngine + k);
  s.rotor.governor_integral_rad = v(kGov);
}

bool finite_inputs(const Inputs& in) noexcept {
  return std::isfinite(in.controls.theta0_rad) && std::isfinite(in.controls.theta1c_rad) &&
         std::isfinite(in.controls.theta1s_rad) && std::isfinite(in.controls.tail_collective_rad) &&
         in.env.wind_ned_mps.allFinite() && in.env.gust_ned_mps.allFinite() &&
         !std::isnan(in.env.height_above_surface_m) && std::isfinite(in.env.altitude_m) &&
         std::isfinite(in.env.delta_temperature_K) && in.external_force_body_N.allFinite() &&
         in.external_moment_body_Nm.allFinite();
}

Params validated(Params p) {
  if (auto err = validate(p)) throw std::invalid_argument(err->text());
  return p;
}

}  // namespace

struct Model::Derivative {
  Flat v;
};

const char* to_string(Status s) noexcept {
  switch (s) {
    case Status::ok: return "ok";
    case Status::nan_input: return "input is NaN or infinite";
    case Status::nan_body_position: return "body position is NaN";
    case Status::nan_body_velocity: return "body velocity is NaN";
    case Status::nan_attitude: return "attitude quaternion is NaN";
    case Status::nan_body_rate: return "body angular rate is NaN";
    case Status::nan_blade_flap: return "blade flap angle or rate is NaN";
    case Status::nan_blade_lag: return "blade lag angle or rate is NaN";
    case Status::nan_inflow: return "main-rotor inflow is NaN";
    case Status::nan_rotor_speed: return "rotor speed or azimuth is NaN";
    case Status::nan_tail_inflow: return "tail-rotor inflow is NaN";
    case Status::nan_engine: return "engine torque or governor state is NaN";
    case Status::diverged_body_rate: return "body angular rate diverged (above 10 rad/s)";
    case Status::diverged_body_velocity: return "body velocity diverged (above 300 m/s)";
    case Status::diverged_blade_flap: return "blade flap diverged (above 60 deg)";
    case Status::diverged_blade_lag: return "blade lag diverged (above 60 deg)";
    case Status::diverged_rotor_speed: return "rotor speed diverged (outside 0.2 to 2 times nominal)";
  }
  return "unknown";
}

Model::Model(Params params)
    : p_(validated(std::move(params))),
      rotor_(p_.main_rotor),
      tail_rotor_(p_.tail_rotor, p_.main_rotor.rotation),
      airframe_(p_, rotor_.body_to_hub()) {
  const MainRotor& m = p_.main_rotor;
  // Split the aircraft into the blades (carried by the rotor equations) and
  // the fuselage rigid body (everything else), keeping the given total mass,
  // CG and inertia.
  const double nb = m.blade_count;
  const double mb = m.blade_mass_kg;
  fus_mass_kg_ = p_.fuselage.mass_kg - nb * mb;
  fus_cg_body_m_ = -(nb * mb / fus_mass_kg_) * m.hub_position_body_m;
  // The given inertia is that of the whole aircraft with the blades counted
  // as point masses at the hub (the usual presentation of flight-dynamics
  // data, the rotor being a separate module): remove those point masses.
  const Vec3 h = m.hub_position_body_m;
  const Eigen::Matrix3d i_blades = nb * mb * (h.squaredNorm() * Eigen::Matrix3d::Identity() - h * h.transpose());
  Eigen::Matrix3d i_total;
  const Fuselage& f = p_.fuselage;
  i_total << f.ixx_kgm2, 0, -f.ixz_kgm2, 0, f.iyy_kgm2, 0, -f.ixz_kgm2, 0, f.izz_kgm2;
  fus_inertia_kgm2_ = i_total - i_blades;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(fus_inertia_kgm2_);
  if (es.eigenvalues().minCoeff() <= 0.0)
    throw std::invalid_argument(
        "fuselage.ixx_kgm2: the whole-aircraft inertia is smaller than that of the blade masses at the hub");
  Eigen::Matrix<double, 6, 6> a;
  a.setZero();
  a.topLeftCorner<3, 3>() = fus_mass_kg_ * Eigen::Matrix3d::Identity();
  a.topRightCorner<3, 3>() = -fus_mass_kg_ * frames::skew(fus_cg_body_m_);
  a.bottomLeftCorner<3, 3>() = fus_mass_kg_ * frames::skew(fus_cg_body_m_);
  a.bottomRightCorner<3, 3>() = fus_inertia_kgm2_;
  mass_matrix_ = a;
}

double Model::nominal_dt_s(int steps_per_rev) const noexcept {
  return 2.0 * kPi / (steps_per_rev * p_.main_rotor.omega_nominal_radps);
}

double Model::lock_number(double rho) const noexcept {
  const MainRotor& m = p_.main_rotor;
  // lift slope of the tabulated section (0..2 deg)
  const double a = naca0012(0.0349065850398866).lift / 0.0349065850398866;
  return rho * a * m.chord_m * std::pow(m.radius_m, 4) / m.blade_flap_inertia_kgm2;
}

// ------------------------------------------------------------ derivatives
// One evaluation of the equations of motion, component by component, in the
// order JSBSim's executive runs its models: the body's motion through the
// air, the main rotor (its blades' equations and hub loads, its inflow), the
// tail rotor, the airframe, the engines; then the coupled accelerations of
// fuselage, drivetrain and blades, solved together.

// What the orchestration reads: the body's motion relative to the hub's air
// (body axes), each part's air relative to the hub's, and the main rotor's
// kinematics.
struct Model::Eval {
  double rho = 0.0;
  bool captive = false;
  BodyMotion body;
  Vec3 dw_fus = Vec3::Zero(), dw_hs = Vec3::Zero(), dw_vs = Vec3::Zero(), dw_tr = Vec3::Zero();
  Vec3 hub_ned = Vec3::Zero();
  RotorKinematics rotor;
};

// The air at the parts, world NED: read from the air field at the step's
// first evaluation (where the parts are then) and held over its other three.
// A blade tip moves about 0.5 m in a 2.6 ms step, less than the airwake
// table's spacing (0.7 m and more) and its turbulence's (1 m): the field is a
// zero-order hold at the step's rate, as any gust input is, for a quarter of
// the lookups. The parts are read in kinematics and the blade elements by the
// main rotor, at the first evaluation; derivatives marks the air sampled
// once both are in.
struct Model::AirAtParts {
  bool sampled = false;
  std::array<Vec3, 5> parts;  // hub, fuselage reference, horizontal and vertical stabilizer, tail rotor
  ElementAir elements;
};

struct Model::Accelerations {
  Vec3 a_cg, alpha;
  double rotor_accel = 0.0;
};

void Model::derivatives(const State& x, const Inputs& in, double rho, double /*speed_of_sound*/, bool captive,
                        Derivative& d, Outputs* out, AirAtParts* air) const noexcept {
  const Eval ev = kinematics(x, in, rho, captive, air);
  // The main rotor.
  RotorLoads rl;
  RotorAir rotor_air;
  if (air != nullptr) {
    rotor_air.field = in.env.air_field;
    rotor_air.hub_ned_m = ev.hub_ned;
    rotor_air.hub_air_ned_mps = air->parts[0];
    rotor_air.sample = !air->sampled;
    rotor_air.held = &air->elements;
  }
  rotor_.loads(x.rotor, in.controls, ev.body, ev.rotor, rho, air != nullptr ? &rotor_air : nullptr, rl);
  const int nb = p_.main_rotor.blade_count;
  for (int k = 0; k < nb; ++k) {
    const auto u = static_cast<std::size_t>(k);
    d.v(kFlap + k) = x.rotor.flap_rate_radps[u];
    d.v(kLag + k) = x.rotor.lag_rate_radps[u];
    if (out != nullptr) {
      out->flap_rad[u] = x.rotor.flap_rad[u];
      out->lag_rad[u] = x.rotor.lag_rad[u];
    }
  }
  for (int k = nb; k < kMaxBlades; ++k) {
    d.v(kFlap + k) = d.v(kFlapRate + k) = d.v(kLag + k) = d.v(kLagRate + k) = 0.0;
  }
  for (int k = 0; k < 3; ++k) d.v(kInflow + k) = rl.inflow_rate[static_cast<std::size_t>(k)];
  if (out != nullptr) out->inflow_ratio = ev.rotor.lam0_eff;
  // The tail rotor.
  TailRotorInput tin;
  tin.velocity_through_air_body_mps =
      ev.body.v_air_body_mps + ev.body.omega_body_radps.cross(p_.tail_rotor.position_body_m) - ev.dw_tr;
  tin.main_rotor_speed_radps = ev.rotor.big_omega;
  tin.inflow = x.rotor.tail_inflow;
  tin.collective_rad = in.controls.tail_collective_rad;
  tin.density_kgpm3 = rho;
  tin.drive_failed = in.tail_rotor_drive_failed;
  const TailRotorLoads tr = tail_rotor_.loads(tin);
  d.v(kTail) = tr.inflow_rate;
  // The airframe.
  AirframeInput ain;
  ain.v_air_body_mps = ev.body.v_air_body_mps;
  ain.omega_body_radps = ev.body.omega_body_radps;
  ain.density_kgpm3 = rho;
  ain.dw_fuselage_mps = ev.dw_fus;
  ain.dw_horizontal_mps = ev.dw_hs;
  ain.dw_vertical_mps = ev.dw_vs;
  ain.wake.inflow = ev.rotor.lam0;
  ain.wake.inflow_at_disc = ev.rotor.lam0_eff;
  ain.wake.advance_ratio = ev.rotor.mu;
  ain.wake.climb_inflow = ev.rotor.mu_z;
  ain.wake.tip_speed_mps = ev.rotor.omega_r;
  ain.wake.hub_velocity_rotor_mps = ev.rotor.v_hub;
  ain.wake.blade_force_rotor_N = rl.f_aero;
  ain.wake.thrust_N = rl.thrust;
  const AirframeLoads af = airframe_.loads(ain);
  // The engines and the governor.
  EngineInput ein;
  ein.rotor_speed_radps = ev.rotor.big_omega;
  ein.omega_nominal_radps = p_.main_rotor.omega_nominal_radps;
  ein.governor_integral_rad = x.rotor.governor_integral_rad;
  ein.torque_Nm = x.rotor.engine_torque_Nm;
  ein.failed = in.failed_engines;
  const EngineOutput en = engines(p_.engines, ein);
  for (int k = 0; k < kMaxEngines; ++k) d.v(kEngine + k) = en.torque_rate_Nmps[static_cast<std::size_t>(k)];
  d.v(kGov) = en.governor_integral_rate;
  // Everything together.
  const Accelerations acc = coupled_solve(x, in, ev, rl, tr, af, en, d);
  if (out != nullptr) fill_outputs(x, ev, rl, tr, af, en, acc, *out);
  if (air != nullptr) air->sampled = true;  // held over the step's other evaluations
}

Model::Eval Model::kinematics(const State& x, const Inputs& in, double rho, bool captive,
                              AirAtParts* air_at) const noexcept {
  Eval ev;
  ev.rho = rho;
  ev.captive = captive;
  BodyMotion& bm = ev.body;
  bm.r_wb = x.body.q_world_body.toRotationMatrix();
  bm.omega_body_radps = x.body.omega_body_radps;
  bm.gravity_body_mps2 = bm.r_wb.transpose() * Vec3(0.0, 0.0, kG);
  Vec3 wind_ned = in.env.wind_ned_mps + in.env.gust_ned_mps;
  if (air_at != nullptr) {
    // The air at the hub is the rotor's freestream; the other parts feel
    // their own air's difference from it.
    const MainRotor& mr = p_.main_rotor;
    const common::BodyKinematics& b = x.body;
    ev.hub_ned = b.point_position_ned(mr.hub_position_body_m);
    if (!air_at->sampled) {
      const std::array<Vec3, 5> at{ev.hub_ned, b.point_position_ned(p_.fuselage.aero_reference_body_m),
                                   b.point_position_ned(p_.horizontal_stabilizer.position_body_m),
                                   b.point_position_ned(p_.vertical_stabilizer.position_body_m),
                                   b.point_position_ned(p_.tail_rotor.position_body_m)};
      in.env.air_field->velocity_ned(at.data(), air_at->parts.data(), at.size());
    }
    const std::array<Vec3, 5>& air = air_at->parts;
    wind_ned = air[0];
    ev.dw_fus = bm.r_wb.transpose() * (air[1] - air[0]);
    ev.dw_hs = bm.r_wb.transpose() * (air[2] - air[0]);
    ev.dw_vs = bm.r_wb.transpose() * (air[3] - air[0]);
    ev.dw_tr = bm.r_wb.transpose() * (air[4] - air[0]);
  }
  const Vec3 wind_body = bm.r_wb.transpose() * wind_ned;
  const Vec3 v_body = bm.r_wb.transpose() * x.body.velocity_ned_mps;
  bm.v_air_body_mps = v_body - wind_body;  // CG velocity relative to the air, body axes
  ev.rotor = rotor_.kinematics(x.rotor, bm, in.env.height_above_surface_m);
  return ev;
}

// The coupled accelerations: fuselage 6-DOF (about the CG, with the fuselage
// CG offset), drivetrain, and the blades' inertial reactions, solved
// together; then the blades' accelerations and the body's derivatives.
Model::Accelerations Model::coupled_solve(const State& x, const Inputs& in, const Eval& ev, const RotorLoads& rl,
                                          const TailRotorLoads& trl, const AirframeLoads& af, const EngineOutput& en,
                                          Derivative& d) const noexcept {
  const MainRotor& m = p_.main_rotor;
  const TailRotor& tr = p_.tail_rotor;
  const int nb = m.blade_count;
  const double sgn = ev.rotor.sgn;
  const bool captive = ev.captive;
  const Vec3& up = ev.rotor.up;
  const Vec3& omega = ev.body.omega_body_radps;
  const Vec3& gravity_body = ev.body.gravity_body_mps2;
  const Eigen::Matrix3d& t_hb = rotor_.body_to_hub();
  const Vec3 r_hub = m.hub_position_body_m;
  const Eigen::Matrix3d t_bh = t_hb.transpose();
  const double q_tr_ref = tr.speed_ratio * trl.torque_Nm;
  // In captive mode the engines deliver exactly what holds the rotor speed.
  const double q_eng_used = captive ? q_tr_ref - rl.m_hub.dot(up) : en.delivered_torque_Nm;
  const Vec3 m_hub_perp = rl.m_hub - rl.m_hub.dot(up) * up;
  const Vec3 m_rotor_rc =
      m_hub_perp - q_eng_used * up - ev.rotor.w_h.cross(m.drivetrain_inertia_kgm2 * ev.rotor.big_omega * up);
  const Vec3 f_rotor = t_bh * rl.f_hub;
  const Vec3 m_rotor = sgn * (t_bh * m_rotor_rc);
  const Vec3& f_tr = trl.force_body_N;
  const Vec3 f_total =
      f_rotor + f_tr + af.f_hs + af.f_vs + af.f_fus + in.external_force_body_N + fus_mass_kg_ * gravity_body;
  const Vec3 m_total = r_hub.cross(f_rotor) + m_rotor + tr.position_body_m.cross(f_tr) +
                       p_.horizontal_stabilizer.position_body_m.cross(af.f_hs) +
                       p_.vertical_stabilizer.position_body_m.cross(af.f_vs) +
                       p_.fuselage.aero_reference_body_m.cross(af.f_fus) + in.external_moment_body_Nm +
                       fus_cg_body_m_.cross(fus_mass_kg_ * gravity_body);
  using Mat7 = Eigen::Matrix<double, 7, 7>;
  using Vec7 = Eigen::Matrix<double, 7, 1>;
  Mat7 a7 = Mat7::Zero();
  Vec7 b7;
  a7.topLeftCorner<6, 6>() = mass_matrix_;
  a7(6, 6) = m.drivetrain_inertia_kgm2;
  // Blade reactions, moved to the left-hand side.
  RotorJacobian j_fb;
  j_fb.noalias() = t_bh * rl.j_fhub;
  Eigen::Matrix3d perp = Eigen::Matrix3d::Identity() - up * up.transpose();
  RotorJacobian j_mperp;
  j_mperp.noalias() = perp * rl.j_mhub;
  a7.topRows<3>() -= j_fb;
  a7.middleRows<3>(3).noalias() -= frames::skew(r_hub) * j_fb;
  a7.middleRows<3>(3).noalias() -= (sgn * t_bh) * j_mperp;
  a7.row(6).noalias() -= up.transpose() * rl.j_mhub;
  b7.head<3>() = f_total - fus_mass_kg_ * omega.cross(omega.cross(fus_cg_body_m_));
  b7.segment<3>(3) = m_total - omega.cross(fus_inertia_kgm2_ * omega);
  b7(6) = q_eng_used + rl.m_hub.dot(up) - q_tr_ref;
  Vec7 y;
  if (captive) {
    // Fuselage and rotor speed held: blades see no hub acceleration; the
    // reported accelerations are those the loads would give the free aircraft.
    y.setZero();
  } else {
    y = a7.partialPivLu().solve(b7);
  }
  RotorRow z;
  z.segment<3>(0) = (t_hb * (y.head<3>() - r_hub.cross(y.segment<3>(3)))).transpose();
  z.segment<3>(3) = (sgn * (t_hb * y.segment<3>(3))).transpose();
  z(6) = y(6);
  for (int k = 0; k < nb; ++k) {
    const auto u = static_cast<std::size_t>(k);
    d.v(kFlapRate + k) = rl.ddbeta0[u] + rl.g_beta[u].dot(z);
    d.v(kLagRate + k) = rl.ddzeta0[u] + rl.g_zeta[u].dot(z);
  }
  Accelerations acc;
  if (captive) {
    const Vec7 y_free = a7.partialPivLu().solve(b7);
    acc.a_cg = y_free.head<3>();
    acc.alpha = y_free.segment<3>(3);
    acc.rotor_accel = 0.0;
  } else {
    acc.a_cg = y.head<3>();
    acc.alpha = y.segment<3>(3);
    acc.rotor_accel = y(6);
  }
  body_derivatives(x, ev, acc, d);
  return acc;
}

// The rigid body's and the rotor azimuth's derivatives from the solved
// accelerations (held in captive mode, with the engines and governor).
void Model::body_derivatives(const State& x, const Eval& ev, const Accelerations& acc, Derivative& d) const noexcept {
  d.v(kPsi) = ev.rotor.big_omega;
  d.v(kOmegaR) = acc.rotor_accel;
  if (ev.captive) {
    d.v.head<13>().setZero();
    // engines and governor held at what the rotor takes
    for (int k = 0; k < kMaxEngines; ++k) d.v(kEngine + k) = 0.0;
    d.v(kGov) = 0.0;
    return;
  }
  const frames::Quat& q = x.body.q_world_body;
  const Vec3& omega = ev.body.omega_body_radps;
  d.v.segment<3>(kPos) = x.body.velocity_ned_mps;
  d.v.segment<3>(kVel) = ev.body.r_wb * acc.a_cg;
  const double qw = q.w(), qx = q.x(), qy = q.y(), qz = q.z();
  const double p = omega.x(), qq = omega.y(), rr = omega.z();
  d.v(kQuat) = -0.5 * (qx * p + qy * qq + qz * rr);
  d.v(kQuat + 1) = 0.5 * (qw * p + qy * rr - qz * qq);
  d.v(kQuat + 2) = 0.5 * (qw * qq + qz * p - qx * rr);
  d.v(kQuat + 3) = 0.5 * (qw * rr + qx * qq - qy * p);
  d.v.segment<3>(kOmega) = acc.alpha;
}

void Model::fill_outputs(const State& x, const Eval& ev, const RotorLoads& rl, const TailRotorLoads& tr,
                         const AirframeLoads& af, const EngineOutput& en, const Accelerations& acc,
                         Outputs& out) const noexcept {
  const int nb = p_.main_rotor.blade_count;
  const double big_omega = ev.rotor.big_omega;
  out.thrust_N = rl.thrust;
  out.main_rotor_torque_Nm = rl.torque_aero;
  out.main_rotor_power_W = rl.torque_aero * big_omega;
  out.tail_rotor_thrust_N = tr.thrust_N;
  out.tail_rotor_torque_Nm = tr.torque_Nm;
  out.tail_rotor_power_W = tr.power_W;
  out.total_shaft_power_W = out.main_rotor_power_W + tr.power_W;
  out.engine_power_W = en.delivered_torque_Nm * big_omega;
  out.governor_torque_command_Nm = en.governor_command_Nm;
  double cone = 0.0, b1c = 0.0, b1s = 0.0;
  for (int k = 0; k < nb; ++k) {
    const double psi = x.rotor.azimuth_rad + 2.0 * kPi * k / nb;
    const double bk = x.rotor.flap_rad[static_cast<std::size_t>(k)];
    cone += bk / nb;
    b1c += 2.0 * bk * std::cos(psi) / nb;
    b1s += 2.0 * bk * std::sin(psi) / nb;
  }
  out.coning_rad = cone;
  out.flap_1c_rad = b1c;
  out.flap_1s_rad = b1s;
  out.azimuth_rad = x.rotor.azimuth_rad;
  out.rotor_speed_radps = big_omega;
  const Vec3& v_air = ev.body.v_air_body_mps;
  const double vt = v_air.norm();
  out.airspeed_mps = vt;
  out.angle_of_attack_rad = std::atan2(v_air.z(), v_air.x());
  out.sideslip_rad = vt > 1e-6 ? std::asin(std::clamp(v_air.y() / vt, -1.0, 1.0)) : 0.0;
  out.accel_body_mps2 = acc.a_cg;
  out.alpha_body_radps2 = acc.alpha;
  out.specific_force_body_mps2 = acc.a_cg - ev.body.gravity_body_mps2;
  out.rotor_accel_radps2 = acc.rotor_accel;
  out.air_density_kgpm3 = ev.rho;
  out.stabilizer_downwash_mps = af.hs_downwash_mps;
  out.stabilizer_in_wake = af.hs_in_wake;
  out.stabilizer_angle_of_attack_rad = af.hs_alpha_rad;
}

void Model::evaluate(const State& state, const Inputs& inputs, Outputs& out) const noexcept {
  const atmosphere::AirState air = atmosphere::isa(inputs.env.altitude_m, inputs.env.delta_temperature_K);
  Derivative d;
  AirAtParts at;
  derivatives(state, inputs, air.density_kgpm3, air.speed_of_sound_mps, false, d, &out,
              inputs.env.air_field != nullptr ? &at : nullptr);
}

Status Model::step(State& state, const Inputs& in, double dt, Outputs* out) const noexcept {
  return integrate(state, in, dt, false, out);
}

Status Model::step_captive(State& state, const Inputs& in, double dt, Outputs* out) const noexcept {
  const Status st = integrate(state, in, dt, true, out);
  if (st == Status::ok) {
    // hold the engines at the torque the rotor and tail rotor take
    const double q = std::max(
        out != nullptr ? out->main_rotor_torque_Nm + p_.tail_rotor.speed_ratio * out->tail_rotor_torque_Nm : 0.0, 0.0);
    for (int k = 0; k < p_.engines.count; ++k)
      state.rotor.engine_torque_Nm[static_cast<std::size_t>(k)] = q / p_.engines.count;
    if (p_.engines.governor_ki_Nmprad > 0) state.rotor.governor_integral_rad = q / p_.engines.governor_ki_Nmprad;
  }
  return st;
}

Status Model::integrate(State& state, const Inputs& in, double dt, bool captive, Outputs* out) const noexcept {
  if (!finite_inputs(in) || !std::isfinite(dt) || !(dt > 0.0)) return Status::nan_input;
  const atmosphere::AirState air = atmosphere::isa(in.env.altitude_m, in.env.delta_temperature_K);
  const double rho = air.density_kgpm3, a = air.speed_of_sound_mps;

  // Classical fourth-order Runge-Kutta on the whole state; each stage solves
  // the blade and fuselage accelerations together.
  Flat x0, xs, acc;
  pack(state, x0);
  State stage = state;
  Derivative k;
  AirAtParts at;  // read at this first evaluation, held over the others
  AirAtParts* air_at = in.env.air_field != nullptr ? &at : nullptr;
  derivatives(stage, in, rho, a, captive, k, out, air_at);
  acc = k.v;
  xs = x0 + (0.5 * dt) * k.v;
  unpack(xs, stage);
  derivatives(stage, in, rho, a, captive, k, nullptr, air_at);
  acc += 2.0 * k.v;
  xs = x0 + (0.5 * dt) * k.v;
  unpack(xs, stage);
  derivatives(stage, in, rho, a, captive, k, nullptr, air_at);
  acc += 2.0 * k.v;
  xs = x0 + dt * k.v;
  unpack(xs, stage);
  derivatives(stage, in, rho, a, captive, k, nullptr, air_at);
  acc += k.v;
  xs = x0 + (dt / 6.0) * acc;

  // Checks before committing the new state.
  if (!xs.segment<3>(kPos).allFinite()) return Status::nan_body_position;
  if (!xs.segment<3>(kVel).allFinite()) return Status::nan_body_velocity;
  if (!xs.segment<4>(kQuat).allFinite() || xs.segment<4>(kQuat).norm() < 1e-6) return Status::nan_attitude;
  if (!xs.segment<3>(kOmega).allFinite()) return Status::nan_body_rate;
  const int nb = p_.main_rotor.blade_count;
  for (int j = 0; j < nb; ++j) {
    if (!std::isfinite(xs(kFlap + j)) || !std::isfinite(xs(kFlapRate + j))) return Status::nan_blade_flap;
    if (!std::isfinite(xs(kLag + j)) || !std::isfinite(xs(kLagRate + j))) return Status::nan_blade_lag;
  }
  if (!xs.segment<3>(kInflow).allFinite()) return Status::nan_inflow;
  if (!std::isfinite(xs(kPsi)) || !std::isfinite(xs(kOmegaR))) return Status::nan_rotor_speed;
  if (!std::isfinite(xs(kTail))) return Status::nan_tail_inflow;
  if (!xs.segment<kMaxEngines + 1>(kEngine).allFinite()) return Status::nan_engine;
  if (xs.segment<3>(kOmega).norm() > 10.0) return Status::diverged_body_rate;
  if (xs.segment<3>(kVel).norm() > 300.0) return Status::diverged_body_velocity;
  for (int j = 0; j < nb; ++j) {
    if (std::fabs(xs(kFlap + j)) > 60.0 * kPi / 180.0) return Status::diverged_blade_flap;
    if (std::fabs(xs(kLag + j)) > 60.0 * kPi / 180.0) return Status::diverged_blade_lag;
  }
  const double on = p_.main_rotor.omega_nominal_radps;
  if (xs(kOmegaR) < 0.2 * on || xs(kOmegaR) > 2.0 * on) return Status::diverged_rotor_speed;

  xs(kPsi) = std::remainder(xs(kPsi), 2.0 * kPi);
  if (xs(kPsi) < 0.0) xs(kPsi) += 2.0 * kPi;
  unpack(xs, state);
  state.time_s += dt;
  return Status::ok;
}

State Model::initial_state(const Vec3& position_ned_m, const Vec3& velocity_ned_mps,
                           double heading_rad) const noexcept {
  State s;
  s.body.position_ned_m = position_ned_m;
  s.body.velocity_ned_mps = velocity_ned_mps;
  s.body.q_world_body = frames::quat_from_euler({0.0, 0.0, heading_rad});
  const MainRotor& m = p_.main_rotor;
  const double rho = atmosphere::isa(-position_ned_m.z()).density_kgpm3;
  const double omega_r = m.omega_nominal_radps * m.radius_m;
  const double ct = p_.fuselage.mass_kg * kG / (rho * kPi * m.radius_m * m.radius_m * omega_r * omega_r);
  s.rotor.inflow[0] = std::sqrt(ct / 2.0);
  s.rotor.speed_radps = m.omega_nominal_radps;
  const double gamma = lock_number(rho);
  const double sigma = m.blade_count * m.chord_m / (kPi * m.radius_m);
  const double theta75 = 6.0 * ct / (sigma * 5.73) + 1.5 * s.rotor.inflow[0];
  const double cone = gamma / 8.0 * (theta75 - 4.0 / 3.0 * s.rotor.inflow[0]) /
                      (1.0 + 1.5 * m.hinge_offset_m / (m.radius_m - m.hinge_offset_m));
  for (int k = 0; k < m.blade_count; ++k) s.rotor.flap_rad[static_cast<std::size_t>(k)] = cone;
  // Hover torque guess from momentum theory with a figure of merit of 0.7.
  const double thrust = p_.fuselage.mass_kg * kG;
  const double power = thrust * std::sqrt(thrust / (2.0 * rho * kPi * m.radius_m * m.radius_m)) / 0.7;
  const double torque = power / m.omega_nominal_radps;
  for (int k = 0; k < p_.engines.count; ++k)
    s.rotor.engine_torque_Nm[static_cast<std::size_t>(k)] = torque / p_.engines.count;
  if (p_.engines.governor_ki_Nmprad > 0) s.rotor.governor_integral_rad = torque / p_.engines.governor_ki_Nmprad;
  return s;
}

}  // namespace hsim::heli
