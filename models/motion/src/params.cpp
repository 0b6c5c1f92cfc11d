#include "motion/params.hpp"

#include <cmath>
#include <numbers>
#include <string>

#include "motion/stewart.hpp"

namespace hsim::motion {

StewartGeometry semi_regular_hexagon(const HexagonSpec& s) {
  // Base joint pairs centred on 0, 120, 240 deg; platform pairs on 60, 180,
  // 300 deg, so each leg runs from a base pair to the neighbouring platform
  // pair (the usual 6-6 layout, Fichter 1986).
  StewartGeometry g;
  const double pi = std::numbers::pi;
  for (int k = 0; k < 3; ++k) {
    const double cb = 2.0 * pi / 3.0 * k;
    const double cp = cb + pi / 3.0;
    for (int j = 0; j < 2; ++j) {
      const double sign = j == 0 ? -1.0 : 1.0;
      const double ab = cb + sign * 0.5 * s.base_pair_angle_rad;
      // Leg 2k+j pairs base joint (k, j) with the platform joint of the
      // adjacent pair nearest to it.
      const double ap =
          j == 0 ? cp - 2.0 * pi / 3.0 + 0.5 * s.platform_pair_angle_rad : cp - 0.5 * s.platform_pair_angle_rad;
      const std::size_t i = static_cast<std::size_t>(2 * k + j);
      g.base_joint_m[i] = Vec3(s.base_radius_m * std::cos(ab), s.base_radius_m * std::sin(ab), 0.0);
      g.platform_joint_m[i] = Vec3(s.platform_radius_m * std::cos(ap), s.platform_radius_m * std::sin(ap), 0.0);
    }
  }
  g.neutral_height_m = s.neutral_height_m;
  const double l0 = StewartKinematics(g).neutral_lengths()[0];
  g.min_length_m = l0 - 0.5 * s.stroke_m;
  g.max_length_m = l0 + 0.5 * s.stroke_m;
  return g;
}

MotionParams default_motion_params() {
  MotionParams p;
  p.head_position_body_m = Vec3(4.5, -0.6, -0.9);  // AW101-class pilot's seat from the CG (estimate, see README)
  p.geometry = semi_regular_hexagon(HexagonSpec{});
  // Small-platform scaling: the filters keep the published break frequencies;
  // the gains keep a 0.2 g step inside the surge envelope (see README).
  p.washout.translation[0].scale = 0.3;
  p.washout.translation[1].scale = 0.3;
  p.washout.translation[2].scale = 0.5;
  p.washout.translation[0].limit_mps2 = 3.0;
  p.washout.translation[1].limit_mps2 = 3.0;
  p.washout.translation[2].limit_mps2 = 3.0;
  for (auto& r : p.washout.rotation) r.scale = 0.5;
  for (auto& r : p.washout.rotation) r.limit_radps = units::deg_to_rad(30.0);
  const double a15 = units::deg_to_rad(15.0);
  p.washout.pose_limit = {0.10, 0.10, 0.08, a15, a15, a15};
  return p;
}

namespace {
common::ParamError bad(const std::string& key, const std::string& what) { return {key, what}; }
bool pos(double v) { return std::isfinite(v) && v > 0.0; }
}  // namespace

common::Validation validate(const MotionParams& p) {
  static const char* axis[3] = {"x", "y", "z"};
  static const char* rot[3] = {"roll", "pitch", "yaw"};
  for (std::size_t i = 0; i < 3; ++i) {
    const auto& t = p.washout.translation[i];
    const std::string k = std::string("washout.") + axis[i];
    if (t.order != 2 && t.order != 3) return bad(k + ".order", "must be 2 or 3");
    if (!pos(t.omega_radps)) return bad(k + ".omega_radps", "must be > 0");
    if (!pos(t.zeta)) return bad(k + ".zeta", "must be > 0");
    if (t.order == 3 && !pos(t.omega_b_radps)) return bad(k + ".omega_b_radps", "must be > 0");
    if (!(t.limit_mps2 > 0.0)) return bad(k + ".limit_mps2", "must be > 0");
    const auto& r = p.washout.rotation[i];
    const std::string kr = std::string("washout.") + rot[i];
    if (r.order != 1 && r.order != 2) return bad(kr + ".order", "must be 1 or 2");
    if (!pos(r.omega_radps)) return bad(kr + ".omega_radps", "must be > 0");
    if (r.order == 2 && !pos(r.zeta)) return bad(kr + ".zeta", "must be > 0");
    if (!(r.limit_radps > 0.0)) return bad(kr + ".limit_radps", "must be > 0");
  }
  if (!pos(p.washout.tilt.omega_radps)) return bad("washout.tilt.omega_radps", "must be > 0");
  if (!pos(p.washout.tilt.max_rate_radps)) return bad("washout.tilt.max_rate_deg_s", "must be > 0");
  if (!pos(p.washout.tilt.max_tilt_rad)) return bad("washout.tilt.max_tilt_deg", "must be > 0");
  const auto& g = p.geometry;
  if (!(g.max_length_m > g.min_length_m + 2.0 * p.limits.margin_m + p.limits.park_offset_m))
    return bad("geometry.max_length_m", "stroke too short for the margins");
  const Lengths n = StewartKinematics(g).neutral_lengths();
  for (std::size_t i = 0; i < 6; ++i) {
    if (!(n[i] > g.min_length_m + p.limits.margin_m && n[i] < g.max_length_m - p.limits.margin_m))
      return bad("geometry", "neutral pose outside the stroke for actuator " + std::to_string(i + 1));
  }
  if (!pos(p.limits.max_speed_mps)) return bad("limits.max_speed_mps", "must be > 0");
  if (!pos(p.limits.max_accel_mps2)) return bad("limits.max_accel_mps2", "must be > 0");
  if (!pos(p.safety.engage_time_s)) return bad("safety.engage_time_s", "must be > 0");
  if (!pos(p.safety.park_time_s)) return bad("safety.park_time_s", "must be > 0");
  if (!pos(p.safety.watchdog_timeout_s)) return bad("safety.watchdog_timeout_ms", "must be > 0");
  // The FK must work from neutral (non-degenerate geometry).
  const auto fk = StewartKinematics(g).forward(n);
  if (!fk.converged) return bad("geometry", "forward kinematics singular at neutral");
  return {};
}

}  // namespace hsim::motion
