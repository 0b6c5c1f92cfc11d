#include "heli/trim.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "atmosphere/isa.hpp"
#include "common/frames.hpp"
#include "common/units.hpp"

#include <Eigen/LU>

namespace hsim::heli {
namespace {

constexpr double kPi = std::numbers::pi;

// Loop gains of the free-flight phase (rad of blade angle per unit of
// error), chosen for medium helicopters (AW101, UH-60A); the captive phase
// brings them close enough to trim that they only remove small errors.
struct Gains {
  double k_theta = 0.6, ki_theta = 0.3, k_q = 0.25;  // pitch attitude -> theta1s
  double k_phi = 0.4, ki_phi = 0.2, k_p = 0.08;      // roll attitude -> theta1c
  double k_r = 0.8, ki_r = 0.8, k_psi = 0.5;         // yaw rate -> tail collective; heading -> yaw rate
  double k_w = 0.015, ki_w = 0.008, k_h = 0.15;      // climb rate -> collective; altitude -> climb rate
  double k_u = 0.015, ki_u = 0.0015;                 // speed -> pitch attitude (rad per m/s)
  double k_v = 0.015, ki_v = 0.0015;                 // lateral speed -> roll attitude
};

void add_scaled(Outputs& acc, const Outputs& o, double w) {
  acc.thrust_N += w * o.thrust_N;
  acc.main_rotor_torque_Nm += w * o.main_rotor_torque_Nm;
  acc.main_rotor_power_W += w * o.main_rotor_power_W;
  acc.tail_rotor_thrust_N += w * o.tail_rotor_thrust_N;
  acc.tail_rotor_torque_Nm += w * o.tail_rotor_torque_Nm;
  acc.tail_rotor_power_W += w * o.tail_rotor_power_W;
  acc.total_shaft_power_W += w * o.total_shaft_power_W;
  acc.engine_power_W += w * o.engine_power_W;
  acc.governor_torque_command_Nm += w * o.governor_torque_command_Nm;
  acc.inflow_ratio += w * o.inflow_ratio;
  acc.coning_rad += w * o.coning_rad;
  acc.flap_1c_rad += w * o.flap_1c_rad;
  acc.flap_1s_rad += w * o.flap_1s_rad;
  acc.rotor_speed_radps += w * o.rotor_speed_radps;
  acc.airspeed_mps += w * o.airspeed_mps;
  acc.angle_of_attack_rad += w * o.angle_of_attack_rad;
  acc.sideslip_rad += w * o.sideslip_rad;
  acc.specific_force_body_mps2 += w * o.specific_force_body_mps2;
  acc.accel_body_mps2 += w * o.accel_body_mps2;
  acc.alpha_body_radps2 += w * o.alpha_body_radps2;
  acc.rotor_accel_radps2 += w * o.rotor_accel_radps2;
  acc.air_density_kgpm3 += w * o.air_density_kgpm3;
  acc.stabilizer_downwash_mps += w * o.stabilizer_downwash_mps;
  acc.stabilizer_in_wake += w * o.stabilizer_in_wake;
  acc.stabilizer_angle_of_attack_rad += w * o.stabilizer_angle_of_attack_rad;
}

Vec3 ground_velocity(const TrimTarget& t) {
  const double v = units::kt_to_mps(t.speed_kt);
  const double c = std::cos(t.heading_rad), s = std::sin(t.heading_rad);
  return Vec3(v * c - t.lateral_speed_mps * s, v * s + t.lateral_speed_mps * c, -t.climb_mps) + t.wind_ned_mps;
}

}  // namespace

BladeAngles trim_guess(const Model& model, const TrimTarget& t) {
  const Params& p = model.params();
  const MainRotor& m = p.main_rotor;
  const double rho = atmosphere::isa(t.altitude_m).density_kgpm3;
  const double omega_r = m.omega_nominal_radps * m.radius_m;
  const double area = kPi * m.radius_m * m.radius_m;
  const double weight = p.fuselage.mass_kg * 9.80665;
  const double v = units::kt_to_mps(t.speed_kt);
  const double drag = 0.5 * rho * v * v * p.fuselage.drag_area_x_m2;
  const double thrust = std::hypot(weight, drag);
  const double ct = thrust / (rho * area * omega_r * omega_r);
  const double sigma = m.blade_count * m.chord_m / (kPi * m.radius_m);
  const double mu = v / omega_r;
  // Glauert inflow, solved by fixed-point iteration.
  double lam = std::sqrt(ct / 2.0);
  const double alpha_d = drag / weight;  // disc tilt forward
  for (int i = 0; i < 50; ++i) lam = mu * std::tan(alpha_d) + ct / (2.0 * std::sqrt(mu * mu + lam * lam));
  const double a = 6.3;
  // Johnson / Padfield: C_T/sigma = a/2 [theta0 (1/3 + mu^2/2) + tw/4 (1 + mu^2) - lambda/2] with theta0 at the root.
  const double th_root =
      (2.0 * ct / (sigma * a) * 1.03 + lam / 2.0 - m.twist_rad / 4.0 * (1.0 + mu * mu)) / (1.0 / 3.0 + mu * mu / 2.0);
  BladeAngles b;
  b.theta0_rad = th_root + 0.75 * m.twist_rad;
  // Longitudinal cyclic to tilt the disc forward by the drag angle plus the
  // flapping from advance ratio (beta1c ~ -theta1s in this convention).
  b.theta1s_rad = -(alpha_d - m.shaft_tilt_fwd_rad) - 8.0 / 3.0 * mu * (th_root + 0.75 * m.twist_rad) * 0.5;
  b.theta1c_rad = 0.0;
  // Tail rotor: thrust balancing the main-rotor torque, from momentum power.
  const double power = thrust * lam * omega_r * 1.25;  // induced power over a figure of merit of 0.8
  const double torque = power / m.omega_nominal_radps;
  const double arm = std::fabs(p.tail_rotor.position_body_m.x() - m.hub_position_body_m.x());
  const double t_tr = torque / arm;
  const TailRotor& tr = p.tail_rotor;
  const double om_tr = tr.speed_ratio * m.omega_nominal_radps * tr.radius_m;
  const double ct_tr = t_tr / (rho * kPi * tr.radius_m * tr.radius_m * om_tr * om_tr);
  const double mu_tr = v / om_tr;
  const double lam_tr = -std::sqrt(std::max(ct_tr, 1e-6) / 2.0) / (1.0 + 4.0 * mu_tr);
  b.tail_collective_rad =
      (2.0 * ct_tr / (tr.solidity * tr.lift_slope_prad) - lam_tr / 2.0) / (1.0 / 3.0 + mu_tr * mu_tr / 2.0);
  return b;
}

using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat6 = Eigen::Matrix<double, 6, 6>;

// Captive ("wind tunnel") trim: the fuselage is held at the target velocity
// and attitude with zero rates and the rotor at its speed, the engines
// delivering the torque it takes (Model::step_captive), while the rotor
// states settle. Unknowns x: the four blade angles and the pitch and roll
// attitude; residuals: the whole-revolution averages of the CG acceleration
// (heading axes, in g) and of the angular acceleration (rad/s^2). Newton's
// method with a finite-difference Jacobian and a backtracking line search.
// Returns false only if the model failed; x and s hold the best point found.
bool captive_trim(const Model& model, const TrimTarget& target, double dt, int steps_per_rev, State& s, Vec6& xv,
                  int& steps) {
  const Params& p = model.params();
  const Vec3 v_ground = ground_velocity(target);
  Inputs cin;
  cin.env.wind_ned_mps = target.wind_ned_mps;
  cin.env.air_field = target.air_field;
  cin.env.altitude_m = target.altitude_m;
  cin.env.height_above_surface_m = target.height_above_surface_m;
  Outputs co;
  const double ch = std::cos(target.heading_rad), sh = std::sin(target.heading_rad);
  const auto residual = [&](const Vec6& x, State& st, int settle_revs, int avg_revs, bool& ok) {
    cin.controls = BladeAngles{x(0), x(1), x(2), x(3)};
    Vec3 a_sum = Vec3::Zero(), al_sum = Vec3::Zero();
    ok = true;
    st.body.velocity_ned_mps = v_ground;
    st.body.position_ned_m = Vec3(0.0, 0.0, -target.altitude_m);
    st.body.q_world_body = frames::quat_from_euler({x(5), x(4), target.heading_rad});
    st.body.omega_body_radps.setZero();
    st.rotor.speed_radps = p.main_rotor.omega_nominal_radps;
    const int total = (settle_revs + avg_revs) * steps_per_rev;
    for (int k = 0; k < total && ok; ++k) {
      ok = model.step_captive(st, cin, dt, &co) == Status::ok;
      if (k >= settle_revs * steps_per_rev) {
        const double w = 1.0 / (avg_revs * steps_per_rev);
        a_sum += co.accel_body_mps2 * w;
        al_sum += co.alpha_body_radps2 * w;
      }
    }
    steps += total;
    const Vec3 a_ned = st.body.q_world_body * a_sum;
    Vec6 r;
    r << (a_ned.x() * ch + a_ned.y() * sh) / 9.80665, (-a_ned.x() * sh + a_ned.y() * ch) / 9.80665, a_ned.z() / 9.80665,
        al_sum.x(), al_sum.y(), al_sum.z();
    return r;
  };
  const auto norm = [](const Vec6& r) {
    return std::max(r.head<3>().cwiseAbs().maxCoeff() / 0.002, r.tail<3>().cwiseAbs().maxCoeff() / 0.004);
  };
  bool ok = true;
  Vec6 r = residual(xv, s, 4, 2, ok);
  Mat6 jac;
  const auto jacobian = [&]() {
    const State base = s;
    for (int i = 0; i < 6 && ok; ++i) {
      State st = base;
      Vec6 xp = xv;
      const double h = 0.005;
      xp(i) += h;
      const Vec6 rp = residual(xp, st, 2, 2, ok);
      jac.col(i) = (rp - r) / h;
    }
  };
  jacobian();
  int fails = 0;
  for (int it = 0; it < 25 && ok; ++it) {
    const double n0 = norm(r);
    if (n0 < 1.0) return true;
    Vec6 dx = jac.partialPivLu().solve(r);
    const double big = dx.cwiseAbs().maxCoeff();
    if (!(big < 1e3)) return ok;
    if (big > 0.05) dx *= 0.05 / big;  // at most about 3 deg per iteration
    bool accepted = false;
    for (int ls = 0; ls < 4 && ok; ++ls) {
      const Vec6 xt = xv - dx;
      State st = s;
      const Vec6 rt = residual(xt, st, 2, 2, ok);
      if (norm(rt) < n0 || norm(rt) < 1.0) {
        xv = xt;
        s = st;
        r = rt;
        accepted = true;
        break;
      }
      dx *= 0.5;
    }
    if (!accepted) {
      if (++fails > 3) return ok;  // best point so far; the free-flight loops finish it
      r = residual(xv, s, 2, 2, ok);
      jacobian();
    }
  }
  return ok;
}

TrimResult trim(const Model& model, const TrimTarget& target, const TrimOptions& opt) {
  const Params& p = model.params();
  const double sgn = p.main_rotor.rotation;
  const double dt = opt.dt_s > 0 ? opt.dt_s : model.nominal_dt_s();
  const int steps_per_rev =
      std::max(8, static_cast<int>(std::lround(2.0 * kPi / (p.main_rotor.omega_nominal_radps * dt))));
  const Gains g;

  TrimResult res;
  const Vec3 v_ground = ground_velocity(target);
  State s = model.initial_state(Vec3(0.0, 0.0, -target.altitude_m), v_ground, target.heading_rad);
  BladeAngles ctl = trim_guess(model, target);
  const double v_target = units::kt_to_mps(target.speed_kt);
  // First pitch-attitude guess: the fuselage-drag tilt of the thrust vector.
  const double rho = atmosphere::isa(target.altitude_m).density_kgpm3;
  const double drag = 0.5 * rho * v_target * v_target * p.fuselage.drag_area_x_m2;
  const double theta_guess = -std::atan2(drag, p.fuselage.mass_kg * 9.80665);
  double theta_att = theta_guess, phi_att = 0.0;
  s.body.q_world_body = frames::quat_from_euler({phi_att, theta_att, target.heading_rad});

  // Phase 1, captive ("wind tunnel") trim, see captive_trim(). Above 60 kt
  // it climbs to the target speed in 20 kt steps, each solution starting the
  // next (continuation), which keeps Newton's method in its basin.
  {
    Vec6 xv;
    xv << ctl.theta0_rad, ctl.theta1c_rad, ctl.theta1s_rad, ctl.tail_collective_rad, theta_att, phi_att;
    bool ok = true;
    const double v_kt = target.speed_kt;
    std::array<double, 16> ladder{};
    int rungs = 0;
    for (double vk = 60.0; vk < v_kt - 1e-9 && rungs < 15; vk += 20.0) ladder[static_cast<std::size_t>(rungs++)] = vk;
    ladder[static_cast<std::size_t>(rungs++)] = v_kt;
    for (int i = 0; i < rungs && ok; ++i) {
      TrimTarget t = target;
      t.speed_kt = ladder[static_cast<std::size_t>(i)];
      if (i == 0) {
        const BladeAngles g0 = trim_guess(model, t);
        xv << g0.theta0_rad, g0.theta1c_rad, g0.theta1s_rad, g0.tail_collective_rad, theta_att, phi_att;
      }
      ok = captive_trim(model, t, dt, steps_per_rev, s, xv, res.steps);
    }
    if (ok) {
      ctl = BladeAngles{xv(0), xv(1), xv(2), xv(3)};
      theta_att = xv(4);
      phi_att = xv(5);
    } else {
      // The captive iteration failed: start the loops from the guess.
      s = model.initial_state(Vec3(0.0, 0.0, -target.altitude_m), v_ground, target.heading_rad);
    }
  }
  const BladeAngles guess = ctl;
  const double phi_ref = phi_att;
  s.body.q_world_body = frames::quat_from_euler({phi_att, theta_att, target.heading_rad});
  s.body.velocity_ned_mps = v_ground;
  s.body.position_ned_m = Vec3(0.0, 0.0, -target.altitude_m);
  s.body.omega_body_radps.setZero();
  s.time_s = 0.0;

  Inputs in;
  in.env.wind_ned_mps = target.wind_ned_mps;
  in.env.air_field = target.air_field;
  in.env.height_above_surface_m = target.height_above_surface_m;
  double i_theta = 0, i_phi = 0, i_r = 0, i_w = 0, i_u = 0, i_v = 0;
  const int max_steps = static_cast<int>(opt.max_time_s / dt);
  int good_revs = 0;
  bool frozen = false;
  int frozen_revs = 0;
  BladeAngles ctl_sum{};
  Outputs rev_avg{};
  double pitch_sum = 0, roll_sum = 0, yaw_s = 0, yaw_c = 0;
  double err_u_sum = 0, err_v_sum = 0, err_w_sum = 0;
  Vec3 rate_sum = Vec3::Zero();
  Outputs check_avg{};
  double check_pitch = 0, check_roll = 0, check_yaw_s = 0, check_yaw_c = 0;
  Vec3 check_rates = Vec3::Zero();
  double check_eu = 0, check_ev = 0, check_ew = 0;
  BladeAngles frozen_ctl{};
  Outputs o;
  const double h_ref0 = target.altitude_m;

  for (int n = 0; n < max_steps; ++n) {
    const frames::Euler eu = frames::euler_from_quat(s.body.q_world_body);
    const Vec3 v_air_ned = s.body.velocity_ned_mps - target.wind_ned_mps;
    const double ch = std::cos(target.heading_rad), sh = std::sin(target.heading_rad);
    const double v_fwd = v_air_ned.x() * ch + v_air_ned.y() * sh;
    const double v_lat = -v_air_ned.x() * sh + v_air_ned.y() * ch;
    const double climb = -s.body.velocity_ned_mps.z();
    const double alt = -s.body.position_ned_m.z();
    const Vec3& w = s.body.omega_body_radps;
    const double e_u = v_target - v_fwd, e_v = target.lateral_speed_mps - v_lat;
    const double h_ref = h_ref0 + target.climb_mps * s.time_s;
    const double climb_cmd = target.climb_mps + g.k_h * (h_ref - alt);
    const double e_w = climb_cmd - climb;

    if (!frozen) {
      i_u += e_u * dt;
      i_v += e_v * dt;
      i_w += e_w * dt;
      const double theta_cmd = std::clamp(theta_att - (g.k_u * e_u + g.ki_u * i_u), -0.6, 0.6);
      const double phi_cmd = std::clamp(phi_ref + g.k_v * e_v + g.ki_v * i_v, -0.5, 0.5);
      const double r_cmd = std::clamp(g.k_psi * frames::wrap_pi(target.heading_rad - eu.yaw_rad), -0.2, 0.2);
      const double e_th = theta_cmd - eu.pitch_rad, e_ph = phi_cmd - eu.roll_rad, e_r = r_cmd - w.z();
      i_theta += e_th * dt;
      i_phi += e_ph * dt;
      i_r += e_r * dt;
      ctl.theta1s_rad = guess.theta1s_rad + g.k_theta * e_th + g.ki_theta * i_theta - g.k_q * w.y();
      ctl.theta1c_rad = guess.theta1c_rad - sgn * (g.k_phi * e_ph + g.ki_phi * i_phi - g.k_p * w.x());
      ctl.tail_collective_rad = guess.tail_collective_rad - sgn * (g.k_r * e_r + g.ki_r * i_r);
      ctl.theta0_rad = guess.theta0_rad + g.k_w * e_w + g.ki_w * i_w;
      ctl.theta0_rad =
          std::clamp(ctl.theta0_rad, p.rigging.collective_low_rad - 0.1, p.rigging.collective_high_rad + 0.1);
      in.controls = ctl;
    } else {
      in.controls = frozen_ctl;
    }
    in.env.altitude_m = alt;
    in.env.height_above_surface_m =
        target.height_above_surface_m >= 1e8 ? 1e9 : target.height_above_surface_m + (alt - target.altitude_m);
    const Status st = model.step(s, in, dt, &o);
    ++res.steps;
    if (st != Status::ok) {
      res.message = std::string("model stopped: ") + to_string(st);
      res.state = s;
      res.simulated_s = s.time_s;
      return res;
    }
    const double wgt = 1.0 / steps_per_rev;
    add_scaled(rev_avg, o, wgt);
    pitch_sum += eu.pitch_rad * wgt;
    roll_sum += eu.roll_rad * wgt;
    yaw_s += std::sin(eu.yaw_rad) * wgt;
    yaw_c += std::cos(eu.yaw_rad) * wgt;
    rate_sum += w * wgt;
    err_u_sum += e_u * wgt;
    err_v_sum += e_v * wgt;
    err_w_sum += (target.climb_mps - climb) * wgt;
    ctl_sum.theta0_rad += in.controls.theta0_rad * wgt;
    ctl_sum.theta1c_rad += in.controls.theta1c_rad * wgt;
    ctl_sum.theta1s_rad += in.controls.theta1s_rad * wgt;
    ctl_sum.tail_collective_rad += in.controls.tail_collective_rad * wgt;

    if ((n + 1) % steps_per_rev != 0) continue;
    if (opt.monitor != nullptr) opt.monitor(s, in.controls, o, opt.monitor_context);
    // End of a revolution: judge the averages.
    const double acc = rev_avg.accel_body_mps2.cwiseAbs().maxCoeff();
    const double alp = rev_avg.alpha_body_radps2.cwiseAbs().maxCoeff();
    const double rat = rate_sum.cwiseAbs().maxCoeff();
    const double om_err = std::fabs(rev_avg.rotor_speed_radps / p.main_rotor.omega_nominal_radps - 1.0);
    const bool ok = acc < opt.accel_tol_mps2 && alp < opt.alpha_tol_radps2 && rat < opt.rate_tol_radps &&
                    std::fabs(err_u_sum) < opt.speed_tol_mps && std::fabs(err_v_sum) < opt.speed_tol_mps &&
                    std::fabs(err_w_sum) < opt.climb_tol_mps && om_err < opt.rotor_speed_tol;
    if (frozen) {
      add_scaled(check_avg, rev_avg, 1.0 / opt.check_revolutions);
      check_pitch += pitch_sum / opt.check_revolutions;
      check_roll += roll_sum / opt.check_revolutions;
      check_yaw_s += yaw_s;
      check_yaw_c += yaw_c;
      check_rates += rate_sum / opt.check_revolutions;
      check_eu += err_u_sum / opt.check_revolutions;
      check_ev += err_v_sum / opt.check_revolutions;
      check_ew += err_w_sum / opt.check_revolutions;
      ++frozen_revs;
      if (!ok) {
        frozen = false;  // not steady with the controls held: keep flying the loops
        good_revs = 0;
      } else if (frozen_revs >= opt.check_revolutions) {
        res.converged = true;
        res.message = "converged";
        res.controls = frozen_ctl;
        res.averaged = check_avg;
        res.pitch_rad = check_pitch;
        res.roll_rad = check_roll;
        res.yaw_rad = std::atan2(check_yaw_s, check_yaw_c);
        res.residual_accel_mps2 = check_avg.accel_body_mps2.cwiseAbs().maxCoeff();
        res.residual_alpha_radps2 = check_avg.alpha_body_radps2.cwiseAbs().maxCoeff();
        res.residual_rate_radps = check_rates.cwiseAbs().maxCoeff();
        res.state = s;
        res.simulated_s = s.time_s;
        res.pilot = pilot_controls(p.rigging, res.controls);
        return res;
      }
    } else {
      good_revs = ok ? good_revs + 1 : 0;
      if (good_revs >= 2) {
        frozen = true;
        frozen_revs = 0;
        frozen_ctl = ctl_sum;
        check_avg = Outputs{};
        check_pitch = check_roll = check_yaw_s = check_yaw_c = 0;
        check_rates = Vec3::Zero();
        check_eu = check_ev = check_ew = 0;
      }
    }
    rev_avg = Outputs{};
    pitch_sum = roll_sum = yaw_s = yaw_c = 0;
    rate_sum = Vec3::Zero();
    err_u_sum = err_v_sum = err_w_sum = 0;
    ctl_sum = BladeAngles{};
  }
  res.message = "not converged within the time limit";
  res.controls = ctl;
  res.state = s;
  res.averaged = o;
  const frames::Euler eu = frames::euler_from_quat(s.body.q_world_body);
  res.pitch_rad = eu.pitch_rad;
  res.roll_rad = eu.roll_rad;
  res.yaw_rad = eu.yaw_rad;
  res.simulated_s = s.time_s;
  res.pilot = pilot_controls(p.rigging, res.controls);
  return res;
}

}  // namespace hsim::heli
