#include "hal/visual/visual_geodesy.hpp"

#include <cmath>
#include <numbers>

namespace hsim::hal {

namespace {
constexpr double kE2 = kWgs84F * (2.0 - kWgs84F);  // first eccentricity squared
}

Geodetic geodetic_from_ned(const VisualOrigin& origin, const std::array<double, 3>& ned_m) noexcept {
  const double s = std::sin(origin.latitude_rad);
  const double w2 = 1.0 - kE2 * s * s;
  const double r_n = kWgs84A_m / std::sqrt(w2);
  const double r_m = kWgs84A_m * (1.0 - kE2) / (w2 * std::sqrt(w2));
  Geodetic g;
  g.latitude_rad = origin.latitude_rad + ned_m[0] / (r_m + origin.altitude_m);
  g.longitude_rad = origin.longitude_rad + ned_m[1] / ((r_n + origin.altitude_m) * std::cos(origin.latitude_rad));
  g.altitude_m = origin.altitude_m - ned_m[2];
  return g;
}

std::array<double, 3> ecef_from_geodetic(const Geodetic& g) noexcept {
  const double s = std::sin(g.latitude_rad);
  const double c = std::cos(g.latitude_rad);
  const double r_n = kWgs84A_m / std::sqrt(1.0 - kE2 * s * s);
  return {(r_n + g.altitude_m) * c * std::cos(g.longitude_rad), (r_n + g.altitude_m) * c * std::sin(g.longitude_rad),
          (r_n * (1.0 - kE2) + g.altitude_m) * s};
}

std::array<double, 4> quat_multiply(const std::array<double, 4>& a, const std::array<double, 4>& b) noexcept {
  return {a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3], a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
          a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1], a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0]};
}

std::array<double, 4> quat_ecef_from_ned(double latitude_rad, double longitude_rad) noexcept {
  const double hz = 0.5 * longitude_rad;
  const double hy = 0.5 * (-0.5 * std::numbers::pi - latitude_rad);
  const std::array<double, 4> rz{std::cos(hz), 0.0, 0.0, std::sin(hz)};
  const std::array<double, 4> ry{std::cos(hy), 0.0, std::sin(hy), 0.0};
  return quat_multiply(rz, ry);
}

std::array<double, 3> quat_angle_axis(const std::array<double, 4>& q_in) noexcept {
  std::array<double, 4> q = q_in;
  if (q[0] < 0.0) {  // same rotation, angle in [0, pi]
    for (double& c : q) c = -c;
  }
  const double v = std::sqrt(q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  if (v < 1e-15) return {0.0, 0.0, 0.0};
  const double angle = 2.0 * std::atan2(v, q[0]);
  return {q[1] / v * angle, q[2] / v * angle, q[3] / v * angle};
}

std::array<double, 3> euler_from_quat(const std::array<double, 4>& q) noexcept {
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  const double roll = std::atan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y));
  const double s = 2.0 * (w * y - z * x);
  const double pitch = std::asin(s > 1.0 ? 1.0 : (s < -1.0 ? -1.0 : s));
  const double yaw = std::atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z));
  return {roll, pitch, yaw};
}

std::array<double, 3> quat_rotate(const std::array<double, 4>& q, const std::array<double, 3>& v) noexcept {
  const std::array<double, 4> p{0.0, v[0], v[1], v[2]};
  const std::array<double, 4> qc{q[0], -q[1], -q[2], -q[3]};
  const std::array<double, 4> r = quat_multiply(quat_multiply(q, p), qc);
  return {r[1], r[2], r[3]};
}

std::array<double, 3> quat_rotate_inverse(const std::array<double, 4>& q, const std::array<double, 3>& v) noexcept {
  return quat_rotate({q[0], -q[1], -q[2], -q[3]}, v);
}

void complete_visual_frame(VisualFrame& f, const VisualOrigin& origin) noexcept {
  f.utc_s = origin.utc_at_zero_s + f.sim_time_s;
  const Geodetic gh = geodetic_from_ned(origin, f.heli.position_ned_m);
  f.heli.latitude_rad = gh.latitude_rad;
  f.heli.longitude_rad = gh.longitude_rad;
  f.heli.altitude_m = gh.altitude_m;
  const auto eh = euler_from_quat(f.heli.q_world_body);
  f.heli.roll_rad = eh[0];
  f.heli.pitch_rad = eh[1];
  f.heli.yaw_rad = eh[2];

  const Geodetic gs = geodetic_from_ned(origin, f.ship.position_ned_m);
  f.ship.latitude_rad = gs.latitude_rad;
  f.ship.longitude_rad = gs.longitude_rad;
  f.ship.altitude_m = gs.altitude_m;
  const auto es = euler_from_quat(f.ship.q_world_ship);
  f.ship.roll_rad = es[0];
  f.ship.pitch_rad = es[1];
  f.ship.yaw_rad = es[2];

  f.hud.vertical_speed_mps = -f.heli.velocity_ned_mps[2];
  const double dn = f.ship.spot_position_ned_m[0] - f.heli.position_ned_m[0];
  const double de = f.ship.spot_position_ned_m[1] - f.heli.position_ned_m[1];
  f.hud.distance_to_spot_m = std::hypot(dn, de);
  double b = std::atan2(de, dn);
  if (b < 0.0) b += 2.0 * std::numbers::pi;
  f.hud.bearing_to_spot_rad = b;
}

}  // namespace hsim::hal
