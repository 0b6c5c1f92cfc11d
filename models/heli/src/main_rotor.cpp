#include "heli/main_rotor.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "common/frames.hpp"
#include "heli/airfoil.hpp"
#include "vecmath/vecmath.hpp"

namespace hsim::heli {
namespace {

constexpr double kPi = std::numbers::pi;
// tan(chi_max / 2) with the wake skew angle chi held at most 1 mrad below 90 deg.
const double kWakeSkewXMax = std::tan(0.5 * (0.5 * kPi - 1e-3));

}  // namespace

MainRotorModel::MainRotorModel(const MainRotor& m) : m_(m) {
  const int ns = m.stations;
  const double span = m.radius_m - m.root_cutout_m;
  const double b_r = m.tip_loss_factor * m.radius_m;
  for (int j = 0; j < ns; ++j) {
    const auto u = static_cast<std::size_t>(j);
    const double lo = m.root_cutout_m + span * j / ns;
    const double hi = m.root_cutout_m + span * (j + 1) / ns;
    st_r_m_[u] = 0.5 * (lo + hi);
    st_dr_m_[u] = hi - lo;
    st_lift_w_[u] = std::clamp((b_r - lo) / (hi - lo), 0.0, 1.0);
    st_twist_rad_[u] = m.twist_rad * (st_r_m_[u] / m.radius_m - 0.75);
  }
  const double c = std::cos(m.shaft_tilt_fwd_rad), s = std::sin(m.shaft_tilt_fwd_rad);
  Eigen::Matrix3d r;
  r << c, 0, s, 0, 1, 0, -s, 0, c;
  Eigen::Matrix3d mirror = Eigen::Matrix3d::Identity();
  mirror(1, 1) = m.rotation;
  body_to_hub_.noalias() = mirror * r;
  for (int k = 0; k < m.blade_count; ++k) {
    blade_cos_[static_cast<std::size_t>(k)] = std::cos(2.0 * kPi * k / m.blade_count);
    blade_sin_[static_cast<std::size_t>(k)] = std::sin(2.0 * kPi * k / m.blade_count);
  }
  tan_delta3_ = std::tan(m.delta3_rad);
}

RotorKinematics MainRotorModel::kinematics(const RotorState& x, const BodyMotion& body,
                                           double height_above_surface_m) const noexcept {
  const MainRotor& m = m_;
  RotorKinematics ev;
  ev.sgn = m.rotation;
  const Eigen::Matrix3d& t_hb = body_to_hub_;
  const Vec3 r_hub = m.hub_position_body_m;
  const Vec3& omega = body.omega_body_radps;
  ev.big_omega = x.speed_radps;
  ev.omega_r = std::max(ev.big_omega * m.radius_m, 1.0);
  ev.up = Vec3(0.0, 0.0, -1.0);
  ev.w_h = ev.sgn * (t_hb * omega);
  ev.a_hub0 = t_hb * (omega.cross(omega.cross(r_hub)) - body.gravity_body_mps2);  // specific, rotor frame
  ev.v_hub = t_hb * (body.v_air_body_mps + omega.cross(r_hub));
  ev.w_tot = ev.w_h + ev.big_omega * ev.up;
  ev.alpha_tot0 = ev.w_h.cross(ev.big_omega * ev.up);

  ev.mu_x = -ev.v_hub.x() / ev.omega_r;  // in-plane air velocity (downstream)
  ev.mu_y = -ev.v_hub.y() / ev.omega_r;
  ev.mu = std::hypot(ev.mu_x, ev.mu_y);
  ev.mu_z = ev.v_hub.z() / ev.omega_r;  // hub moving down = air coming up through the disc (negative inflow)
  double k_ge = 1.0;
  if (m.ground_effect) {
    const double z = std::max(height_above_surface_m, 0.3 * m.radius_m);
    const double ratio = m.radius_m / (4.0 * z);
    k_ge = 1.0 - ratio * ratio;  // Cheeseman & Bennett 1955
  }
  ev.lam0 = x.inflow[0];
  ev.lam_s = x.inflow[1];
  ev.lam_c = x.inflow[2];
  ev.lam0_eff = k_ge * ev.lam0;
  ev.lam0_blade = m.induced_power_factor * ev.lam0_eff;
  return ev;
}

void MainRotorModel::loads(const RotorState& x, const BladeAngles& controls, const BodyMotion& body,
                           const RotorKinematics& kin, double rho, const RotorAir* air, RotorLoads& rl) const noexcept {
  BladeFrames bf;
  blade_frames(x, controls, body, kin, bf, air);
  blade_loads(x, kin, rho, bf, rl);
  hub_jacobians(kin, rl);
  inflow_rates(kin, rho, rl);
}

void MainRotorModel::blade_frames(const RotorState& x, const BladeAngles& ctl, const BodyMotion& body,
                                  const RotorKinematics& ev, BladeFrames& bf, const RotorAir* air) const noexcept {
  const MainRotor& m = m_;
  const int nb = m.blade_count;
  const int ns = m.stations;
  const double e = m.hinge_offset_m;
  const Vec3& up = ev.up;
  // The sines and cosines of every blade's flap and lag angle and of the
  // azimuth, in one vector call.
  const auto unb = static_cast<std::size_t>(nb), uns = static_cast<std::size_t>(ns);
  std::array<double, 2 * kMaxBlades + 1> ang{}, ang_s{}, ang_c{};
  for (std::size_t k = 0; k < unb; ++k) {
    ang[k] = x.flap_rad[k];
    ang[unb + k] = x.lag_rad[k];
  }
  ang[2 * unb] = x.azimuth_rad;
  vecmath::sincos(ang.data(), ang_s.data(), ang_c.data(), 2 * unb + 1);
  const double c_psi0 = ang_c[2 * unb], s_psi0 = ang_s[2 * unb];

  for (int k = 0; k < nb; ++k) {
    const auto u = static_cast<std::size_t>(k);
    BladeFrames::Frame& f = bf.frame[u];
    // blade azimuth psi0 + 2 pi k / N by the angle-sum identities (one sin/cos per evaluation)
    f.cp = c_psi0 * blade_cos_[u] - s_psi0 * blade_sin_[u];
    f.sp = s_psi0 * blade_cos_[u] + c_psi0 * blade_sin_[u];
    const double beta = x.flap_rad[u], dbeta = x.flap_rate_radps[u];
    const double dzeta = x.lag_rate_radps[u];
    f.cb = ang_c[u];
    f.sbt = ang_s[u];
    const double cz = ang_c[unb + u], sz = ang_s[unb + u];
    const Vec3 e_r(-f.cp, f.sp, 0.0), e_t(f.sp, f.cp, 0.0);
    f.e_r1 = cz * e_r - sz * e_t;
    f.e_t1 = sz * e_r + cz * e_t;
    f.b = f.cb * f.e_r1 + f.sbt * up;
    f.n_b = f.cb * up - f.sbt * f.e_r1;
    f.r_h = e * e_r;
    f.w_lag = ev.w_h + (ev.big_omega - dzeta) * up;
    f.w_b = f.w_lag - dbeta * f.e_t1;
    f.theta_b = ctl.theta0_rad + ctl.theta1c_rad * f.cp + ctl.theta1s_rad * f.sp - tan_delta3_ * beta;
  }
  // With an air field: each element's air relative to the hub's, rotor frame.
  if (air != nullptr && air->sample) element_air(*air->field, body, *air, bf, *air->held);
  for (int k = 0; k < nb; ++k) {
    const auto u = static_cast<std::size_t>(k);
    const BladeFrames::Frame& f = bf.frame[u];
    const Vec3 v_hinge = ev.v_hub + ev.w_tot.cross(f.r_h);
    for (int j = 0; j < ns; ++j) {
      const auto uj = static_cast<std::size_t>(j);
      const double rr = st_r_m_[uj];
      Vec3 v_p = v_hinge + f.w_b.cross((rr - e) * f.b);
      if (air != nullptr) v_p -= air->held->dw_rotor[u * uns + uj];
      const double lam_local = ev.lam0_blade + (rr / m.radius_m) * (ev.lam_s * f.sp + ev.lam_c * f.cp);
      Vec3 w_rel = -v_p;
      w_rel.z() += lam_local * ev.omega_r;
      bf.el_ut[u * uns + uj] = -w_rel.dot(f.e_t1);
      bf.el_up[u * uns + uj] = -w_rel.dot(f.n_b);
    }
  }
  vecmath::atan2(bf.el_up.data(), bf.el_ut.data(), bf.el_phi.data(), unb * uns);
}

void MainRotorModel::element_air(const common::AirField& field, const BodyMotion& body, const RotorAir& at,
                                 const BladeFrames& bf, ElementAir& air) const noexcept {
  const MainRotor& m = m_;
  const auto unb = static_cast<std::size_t>(m.blade_count), uns = static_cast<std::size_t>(m.stations);
  const std::size_t n = unb * uns;
  // Rotor frame -> world: the hub's position plus R_wb t_hb^T r.
  const Eigen::Matrix3d to_world = body.r_wb * body_to_hub_.transpose();
  std::array<Vec3, kMaxBlades * kMaxStations> where;
  for (std::size_t k = 0; k < unb; ++k) {
    const BladeFrames::Frame& f = bf.frame[k];
    for (std::size_t j = 0; j < uns; ++j) {
      where[k * uns + j] = at.hub_ned_m + to_world * (f.r_h + (st_r_m_[j] - m.hinge_offset_m) * f.b);
    }
  }
  field.velocity_ned(where.data(), air.elements.data(), n);
  const Eigen::Matrix3d to_rotor = to_world.transpose();
  for (std::size_t i = 0; i < n; ++i) air.dw_rotor[i] = to_rotor * (air.elements[i] - at.hub_air_ned_mps);
}

// The aerodynamic loads of one blade's elements (NACA 0012 sections in the
// element's own inflow angle), summed about its hinge, and their share of the
// rotor's thrust, first harmonic moments and torque.
void MainRotorModel::element_loads(const RotorKinematics& ev, double rho, const BladeFrames& bf, std::size_t u,
                                   RotorLoads& rl, Vec3& f_aero, Vec3& m_aero) const noexcept {
  const MainRotor& m = m_;
  const int ns = m.stations;
  const auto uns = static_cast<std::size_t>(ns);
  const double e = m.hinge_offset_m;
  const double half_rho_c = 0.5 * rho * m.chord_m;
  const Vec3& up = ev.up;
  const BladeFrames::Frame& f = bf.frame[u];
  const double cp = f.cp, sp = f.sp;
  const Vec3 &e_t1 = f.e_t1, &b = f.b, &n_b = f.n_b, &r_h = f.r_h;
  f_aero = Vec3::Zero();
  m_aero = Vec3::Zero();
  for (int j = 0; j < ns; ++j) {
    const auto uj = static_cast<std::size_t>(j);
    const double rr = st_r_m_[uj];
    const double sd = rr - e;
    const double u_t = bf.el_ut[u * uns + uj];
    const double u_p = bf.el_up[u * uns + uj];
    const double u2 = u_t * u_t + u_p * u_p;
    if (u2 < 1e-6) continue;
    const double uu = std::sqrt(u2);
    const double alpha = f.theta_b + st_twist_rad_[uj] - bf.el_phi[u * uns + uj];
    const SectionCoefficients sc = naca0012(alpha);
    const double qd = half_rho_c * st_dr_m_[uj] * uu;  // times velocity components below
    const double cl = sc.lift * st_lift_w_[uj];
    const double cd = sc.drag + m.drag_increment;
    // lift along (-u_p e_t + u_t n), drag along (-u_t e_t - u_p n), both / |U|
    const double ft = qd * (-cl * u_p - cd * u_t);
    const double fn = qd * (cl * u_t - cd * u_p);
    const Vec3 df = ft * e_t1 + fn * n_b;
    f_aero += df;
    m_aero += (sd * b).cross(df);
    const double dt_up = df.dot(up);
    rl.f_aero += df;
    rl.thrust += dt_up;
    rl.mom_s += dt_up * (rr / m.radius_m) * sp;
    rl.mom_c += dt_up * (rr / m.radius_m) * cp;
    rl.torque_aero -= (r_h + sd * b).cross(df).dot(up);
  }
}

void MainRotorModel::blade_loads(const RotorState& x, const RotorKinematics& ev, double rho, const BladeFrames& bf,
                                 RotorLoads& rl) const noexcept {
  const MainRotor& m = m_;
  const int nb = m.blade_count;
  const double s_b = m.blade_first_moment_kgm, i_b = m.blade_flap_inertia_kgm2;
  const double c_sb = s_b / i_b;
  const double m_bl = m.blade_mass_kg;
  const Vec3& up = ev.up;
  for (int k = 0; k < nb; ++k) {
    const auto u = static_cast<std::size_t>(k);
    const BladeFrames::Frame& f = bf.frame[u];
    const double cb = f.cb, sbt = f.sbt;
    const Vec3 &e_r1 = f.e_r1, &e_t1 = f.e_t1, &b = f.b, &r_h = f.r_h, &w_lag = f.w_lag, &w_b = f.w_b;
    const double beta = x.flap_rad[u], dbeta = x.flap_rate_radps[u];
    const double zeta = x.lag_rad[u], dzeta = x.lag_rate_radps[u];

    Vec3 f_aero, m_aero;
    element_loads(ev, rho, bf, u, rl, f_aero, m_aero);

    // Blade equations (rigid slender blade on a spherical hinge, pitch
    // bearing outboard), affine in the unknown accelerations z. The hinge
    // acceleration's Jacobian is j_ah = [I, -skew(r_h), -(r_h x up)], the
    // rotor's angular acceleration's [0, I, up].
    const Vec3 alpha0 = ev.alpha_tot0 - dzeta * ev.w_h.cross(up) - dbeta * w_lag.cross(e_t1);  // + [0 I up] z
    const Vec3 a_h0 =
        ev.a_hub0 + ev.alpha_tot0.cross(r_h) + ev.w_tot.cross(ev.w_tot.cross(r_h));  // specific (gravity removed)
    const Vec3 rh_x_up = r_h.cross(up);
    const Vec3 inertial0 = -s_b * b.cross(a_h0) - i_b * b.cross(w_b) * w_b.dot(b);
    const double q_beta = -m.flap_spring_Nmprad * beta;
    const double q_zeta = -m.lag_spring_Nmprad * zeta - m.lag_damper_Nmsprad * dzeta;
    const Vec3 total0 = m_aero + inertial0;
    const double inv_c2 = 1.0 / std::max(cb * cb, 0.25);
    rl.ddbeta0[u] = e_t1.dot(alpha0) + (q_beta - e_t1.dot(total0)) / i_b;
    rl.ddzeta0[u] = (up.dot(alpha0) - sbt * alpha0.dot(b) + (q_zeta - up.dot(total0)) / i_b) * inv_c2;
    const Vec3 etxb = e_t1.cross(b), upxb = up.cross(b);
    // g = a^T [0 I up] + c v^T j_ah, with v^T skew(r_h) = (v x r_h)^T.
    const auto blade_row = [&](const Vec3& a, const Vec3& v, double scale, RotorRow& g) {
      g.segment<3>(0) = (scale * c_sb) * v.transpose();
      g.segment<3>(3) = scale * (a - c_sb * v.cross(r_h)).transpose();
      g(6) = scale * (a.dot(up) - c_sb * v.dot(rh_x_up));
    };
    blade_row(e_t1, etxb, 1.0, rl.g_beta[u]);
    blade_row(up - sbt * b, upxb, inv_c2, rl.g_zeta[u]);

    // Loads on the hub: hinge force (affine in y) and the moment through the
    // hinge springs, damper and pitch link.
    // The hinge force's Jacobian, j_f = -m_b j_ah + s_b skew(b) j_ab with the
    // blade's angular acceleration j_ab = [0 I up] - e_t1 g_beta - up g_zeta,
    // is [-m_b I, skew(h), h x up] - s_b ((b x e_t1) g_beta + (b x up) g_zeta)
    // with h = m_b r_h + s_b b; its moment about the hub is skew(r_h) j_f.
    // Only the sums over the blades are kept.
    const Vec3 alpha_b0 = alpha0 - rl.ddbeta0[u] * e_t1 - rl.ddzeta0[u] * up;
    const Vec3 f_on_hub0 = f_aero - m_bl * a_h0 - s_b * alpha_b0.cross(b) - s_b * w_b.cross(w_b.cross(b));
    const Vec3 m_on_blade = q_beta * (-e_t1) + q_zeta * (-up) + (q_zeta * sbt / std::max(cb, 0.5)) * e_r1;
    rl.f_hub += f_on_hub0;
    rl.m_hub += r_h.cross(f_on_hub0) - m_on_blade;
    const Vec3 h = m_bl * r_h + s_b * b;
    const Vec3 bxet = -etxb, bxup = -upxb;
    rl.sum_h += h;
    rl.sum_rh += r_h;
    rl.sum_q.noalias() += h * r_h.transpose();  // skew(r_h) skew(h) = h r_h^T - (r_h . h) I
    rl.sum_q.diagonal().array() -= r_h.dot(h);
    rl.sum_rf.noalias() += bxet * rl.g_beta[u];
    rl.sum_rf.noalias() += bxup * rl.g_zeta[u];
    rl.sum_rm.noalias() += r_h.cross(bxet) * rl.g_beta[u];
    rl.sum_rm.noalias() += r_h.cross(bxup) * rl.g_zeta[u];
  }
}

void MainRotorModel::hub_jacobians(const RotorKinematics& ev, RotorLoads& rl) const noexcept {
  const MainRotor& m = m_;
  const Eigen::Matrix3d& t_hb = body_to_hub_;
  const Vec3 r_hub = m.hub_position_body_m;
  const double s_b = m.blade_first_moment_kgm, m_bl = m.blade_mass_kg;
  const int nb = m.blade_count;
  // The hub loads' Jacobians in z, then in y: J_y = J_z T with
  // T = [[t_hb, -t_hb skew(r_hub), 0], [0, sgn t_hb, 0], [0, 0, 1]].
  const auto to_y = [&](const RotorJacobian& jz, RotorJacobian& jy) {
    jy.leftCols<3>().noalias() = jz.leftCols<3>() * t_hb;
    jy.middleCols<3>(3).noalias() = -jy.leftCols<3>() * frames::skew(r_hub);
    jy.middleCols<3>(3).noalias() += ev.sgn * jz.middleCols<3>(3) * t_hb;
    jy.col(6) = jz.col(6);
  };
  RotorJacobian jz;
  jz.leftCols<3>() = (-nb * m_bl) * Eigen::Matrix3d::Identity();
  jz.middleCols<3>(3) = frames::skew(rl.sum_h);
  jz.col(6) = rl.sum_h.cross(ev.up);
  jz.noalias() -= s_b * rl.sum_rf;
  to_y(jz, rl.j_fhub);
  jz.leftCols<3>() = -m_bl * frames::skew(rl.sum_rh);
  jz.middleCols<3>(3) = rl.sum_q;
  jz.col(6) = rl.sum_q * ev.up;
  jz.noalias() -= s_b * rl.sum_rm;
  to_y(jz, rl.j_mhub);
}

// Pitt-Peters (Peters & HaQuang 1988), wind axes: psi_w is the azimuth of
// the downstream in-plane direction.
void MainRotorModel::inflow_rates(const RotorKinematics& ev, double rho, RotorLoads& rl) const noexcept {
  const MainRotor& m = m_;
  const double mu = ev.mu, lam0 = ev.lam0, lam_s = ev.lam_s, lam_c = ev.lam_c, big_omega = ev.big_omega;
  const double norm = rho * kPi * m.radius_m * m.radius_m * ev.omega_r * ev.omega_r;
  const double c_t = rl.thrust / norm;
  const double c_s = rl.mom_s / norm, c_c = rl.mom_c / norm;
  const double lam_tot = lam0 + ev.mu_z;
  const double r_ml = std::sqrt(mu * mu + lam_tot * lam_tot);
  const double v_t = std::max(r_ml, 1e-3);
  const double v_m = std::max((mu * mu + lam_tot * (lam_tot + lam0)) / v_t, 1e-3);
  // X = tan(chi / 2) of the wake skew angle chi = atan2(mu, |lambda|), by
  // tan(chi / 2) = sin chi / (1 + cos chi) = mu / (|lambda| + |(mu, lambda)|);
  // chi is held below 90 deg by 1 mrad.
  const double xx = r_ml > 0.0 ? std::min(mu / (std::fabs(lam_tot) + r_ml), kWakeSkewXMax) : 0.0;
  // downstream direction: air moves (mu_x, mu_y) in hub x, y; azimuth psi
  // with e_r = (-cos psi, sin psi): cos psi_w = -mu_x / mu, sin psi_w = mu_y / mu.
  double cw = 1.0, sw = 0.0;
  if (mu > 1e-6) {
    cw = -ev.mu_x / mu;
    sw = ev.mu_y / mu;
  }
  const double ls_w = lam_s * cw - lam_c * sw, lc_w = lam_c * cw + lam_s * sw;
  const double cs_w = c_s * cw - c_c * sw, cc_w = c_c * cw + c_s * sw;
  // L matrix (wind axes) and its inverse in closed form. Peters & HaQuang
  // write it for the aerodynamic pitch moment C_M (nose up); here the
  // forcing is the first cosine moment of thrust (positive with more lift
  // aft, = -C_M), which flips the sign of the lambda0 <- moment coupling:
  // L = [[1/2, -k], [k, 2(1 - X^2)]] on (lambda0, lambda_c), k = 15 pi X / 64.
  const double k15 = 15.0 * kPi / 64.0 * xx;
  const double l00 = 0.5, l11 = 2.0 * (1.0 + xx * xx), l22 = 2.0 * (1.0 - xx * xx);
  const double det = l00 * l22 + k15 * k15;
  const double li00 = l22 / det, li0c = k15 / det, lic0 = -k15 / det, li22 = l00 / det, li11 = 1.0 / l11;
  const double r0 = c_t - v_t * (li00 * lam0 + li0c * lc_w);
  const double rs = cs_w - v_m * (li11 * ls_w);
  const double rc = cc_w - v_m * (lic0 * lam0 + li22 * lc_w);
  const double m0 = 128.0 / (75.0 * kPi), m1 = 16.0 / (45.0 * kPi);
  const double d0 = big_omega * r0 / m0, ds_w = big_omega * rs / m1, dc_w = big_omega * rc / m1;
  rl.inflow_rate[0] = d0;
  rl.inflow_rate[1] = ds_w * cw + dc_w * sw;
  rl.inflow_rate[2] = dc_w * cw - ds_w * sw;
}

}  // namespace hsim::heli
