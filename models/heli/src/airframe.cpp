#include "heli/airframe.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

#include "heli/airfoil.hpp"

namespace hsim::heli {

AirframeModel::AirframeModel(const Params& p, const Eigen::Matrix3d& body_to_hub) noexcept
    : fuselage_(p.fuselage),
      hs_(p.horizontal_stabilizer),
      vs_(p.vertical_stabilizer),
      rotor_radius_m_(p.main_rotor.radius_m),
      hub_position_body_m_(p.main_rotor.hub_position_body_m),
      body_to_hub_(body_to_hub) {}

// The stabilizers (one NACA 0012 point each), and the fuselage's drag areas
// with the rotor wake washing the fuselage in hover.
AirframeLoads AirframeModel::loads(const AirframeInput& in) const noexcept {
  const RotorWake& wk = in.wake;
  AirframeLoads a;
  const Vec3& v_air = in.v_air_body_mps;
  const Vec3& omega = in.omega_body_radps;
  const double rho = in.density_kgpm3;
  const Surface& hs = hs_;
  Vec3 v = v_air + omega.cross(hs.position_body_m) - in.dw_horizontal_mps;
  if (hs.main_rotor_wake_factor > 0.0) {
    // The rotor's wake: the disc swept along the wake's convection velocity
    // (the air past the hub plus the induced velocity, rotor frame). The
    // disc is normal to the blades' aerodynamic force (the tip-path plane,
    // tilted by the flapping, not the shaft's), and the induced velocity
    // runs against that force. The surface is in the wake where the line
    // through it along the convection velocity meets the disc. There the
    // downwash is the induced velocity on the axis of a semi-infinite vortex
    // cylinder, v_i (1 + s / sqrt(s^2 + R^2)) at s downstream of the disc
    // (v_i at the disc, 2 v_i far downstream as momentum theory has it),
    // normal to the disc; faded out over the outer tenth of the radius. In
    // hover a tail further aft than R is outside it; as the wake skews aft
    // in transition it sweeps over the tail (the pitch-up); at speed the
    // disc tilts forward, the air comes up through it faster than v_i takes
    // it down, and the wake passes above the tail.
    const double v_i = std::max(wk.inflow_at_disc, 0.0) * wk.tip_speed_mps;
    const double f = wk.blade_force_rotor_N.norm();
    const double radius = rotor_radius_m_;
    if (v_i > 0.0 && f > 0.0 && wk.thrust_N > 0.0) {
      const Vec3 down = -wk.blade_force_rotor_N / f;  // the induced velocity's direction
      const Vec3 conv = -wk.hub_velocity_rotor_mps + v_i * down;
      const Vec3 pos = body_to_hub_ * (hs.position_body_m - hub_position_body_m_);
      const double depth = pos.dot(down), sink = conv.dot(down);  // below the disc; the wake's speed away from it
      if (depth > 0.0 && sink > 1e-6) {
        const double t_reach = depth / sink;
        const Vec3 at_disc = pos - t_reach * conv;  // where that line crosses the disc plane
        const double r = at_disc.norm();
        const double edge = std::clamp((radius - r) / (0.1 * radius), 0.0, 1.0);
        const double inside = edge * edge * (3.0 - 2.0 * edge);  // smooth at both ends
        if (inside > 0.0) {
          const double s = t_reach * conv.norm();  // distance downstream along the wake
          const double w = hs.main_rotor_wake_factor * v_i * (1.0 + s / std::sqrt(s * s + radius * radius)) * inside;
          v -= body_to_hub_.transpose() * (w * down);  // the air moves down past the surface
          a.hs_downwash_mps = w;
          a.hs_in_wake = inside;
        }
      }
    }
  }
  const double uu = std::hypot(v.x(), v.z());
  if (hs.area_m2 > 0 && uu > 0.1) {
    a.hs_alpha_rad = std::atan2(v.z(), v.x()) + hs.incidence_rad;
    const SectionCoefficients c = naca0012(a.hs_alpha_rad);
    const double k3d = hs.aspect_ratio / (hs.aspect_ratio + 2.0);
    const double qs = 0.5 * rho * uu * hs.area_m2;  // times velocity components
    a.f_hs = qs * (k3d * c.lift * Vec3(v.z(), 0.0, -v.x()) - c.drag * Vec3(v.x(), 0.0, v.z()));
  }
  const Surface& vs = vs_;
  const Vec3 w = v_air + omega.cross(vs.position_body_m) - in.dw_vertical_mps;
  const double uv = std::hypot(w.x(), w.y());
  if (vs.area_m2 > 0 && uv > 0.1) {
    const SectionCoefficients c = naca0012(std::atan2(w.y(), w.x()) + vs.incidence_rad);
    const double k3d = vs.aspect_ratio / (vs.aspect_ratio + 2.0);
    const double qs = 0.5 * rho * uv * vs.area_m2;
    a.f_vs = qs * (k3d * c.lift * Vec3(w.y(), -w.x(), 0.0) - c.drag * Vec3(w.x(), w.y(), 0.0));
  }
  const Fuselage& fu = fuselage_;
  Vec3 wv = -(v_air + omega.cross(fu.aero_reference_body_m) - in.dw_fuselage_mps);
  if (fu.wake_download_factor > 0) {
    const double lam_tot = wk.inflow + wk.climb_inflow;
    const double skew = lam_tot * lam_tot / std::max(wk.advance_ratio * wk.advance_ratio + lam_tot * lam_tot, 1e-9);
    const Vec3 wake_hub(0.0, 0.0,
                        fu.wake_download_factor * 2.0 * std::max(wk.inflow_at_disc, 0.0) * wk.tip_speed_mps * skew);
    wv += body_to_hub_.transpose() * wake_hub;
  }
  const double wn = wv.norm();
  a.f_fus = 0.5 * rho * wn * Vec3(fu.drag_area_x_m2 * wv.x(), fu.drag_area_y_m2 * wv.y(), fu.drag_area_z_m2 * wv.z());
  return a;
}

}  // namespace hsim::heli
