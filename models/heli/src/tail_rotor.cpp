#include "heli/tail_rotor.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace hsim::heli {

TailRotorModel::TailRotorModel(const TailRotor& p, int main_rotor_rotation) noexcept : p_(p) {
  const double ct = std::cos(p.cant_rad), stc = std::sin(p.cant_rad);
  thrust_dir_body_ = Vec3(0.0, main_rotor_rotation * ct, -stc);
}

// Bailey 1941, NACA Report 716, in the anti-torque direction n.
TailRotorLoads TailRotorModel::loads(const TailRotorInput& in) const noexcept {
  constexpr double kPi = std::numbers::pi;
  const TailRotor& tr = p_;
  TailRotorLoads l;
  if (in.drive_failed) {
    // The shaft is broken: the tail rotor stops driving and loading the
    // transmission; its inflow dies away.
    l.inflow_rate = -in.inflow / tr.inflow_time_constant_s;
    return l;
  }
  const double omega_tr = tr.speed_ratio * in.main_rotor_speed_radps;
  const double omega_r_tr = std::max(omega_tr * tr.radius_m, 1.0);
  const Vec3& v_tr = in.velocity_through_air_body_mps;
  const Vec3& n_tr = thrust_dir_body_;
  const double w_n = v_tr.dot(n_tr);
  const double mu_tr = (v_tr - w_n * n_tr).norm() / omega_r_tr;
  const double lam_c_tr = -w_n / omega_r_tr;
  const double nu = in.inflow;
  const double lam_tr = lam_c_tr - nu;
  const double bb = tr.tip_loss_factor;
  const double th0 = in.collective_rad - 0.75 * tr.twist_rad;
  const double ct_tr = tr.solidity * 0.5 * tr.lift_slope_prad *
                       ((bb * bb / 2 + mu_tr * mu_tr / 4) * lam_tr +
                        (bb * bb * bb / 3 + bb * mu_tr * mu_tr / 2 - 4 * mu_tr * mu_tr * mu_tr / (9 * kPi)) * th0 +
                        (bb * bb * bb * bb / 4 + bb * bb * mu_tr * mu_tr / 4) * tr.twist_rad);
  const double nu_ss = ct_tr / (2.0 * std::max(std::sqrt(mu_tr * mu_tr + lam_tr * lam_tr), 0.01));
  l.inflow_rate = (nu_ss - nu) / tr.inflow_time_constant_s;
  const double area_tr = kPi * tr.radius_m * tr.radius_m;
  const double norm_tr = in.density_kgpm3 * area_tr * omega_r_tr * omega_r_tr;
  l.thrust_N = ct_tr * norm_tr;
  const double cp_tr = -lam_tr * ct_tr + tr.solidity * tr.profile_drag_coefficient / 8.0 * (1.0 + 4.65 * mu_tr * mu_tr);
  l.power_W = cp_tr * norm_tr * omega_r_tr;
  l.torque_Nm = l.power_W / std::max(omega_tr, 1.0);
  l.force_body_N = l.thrust_N * n_tr;
  return l;
}

}  // namespace hsim::heli
