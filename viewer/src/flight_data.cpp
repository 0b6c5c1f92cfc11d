#include "viewer/flight_data.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "viewer/view.hpp"

namespace hsim::viewer {

namespace {
constexpr double kDegPerRad = 180.0 / std::numbers::pi;
constexpr double kKtPerMps = 3600.0 / 1852.0;
constexpr double kFtPerM = 1.0 / 0.3048;
double wrap360(double d) {
  d = std::fmod(d, 360.0);
  return d < 0.0 ? d + 360.0 : d;
}
double wrap180(double d) {
  d = wrap360(d);
  return d > 180.0 ? d - 360.0 : d;
}
}  // namespace

FlightData flight_data(const hal::VisualFrame& f, const hal::VisualScene& s) noexcept {
  FlightData d;
  const hal::VisualHeli& h = f.heli;
  d.airspeed_kt = f.hud.airspeed_mps * kKtPerMps;
  d.groundspeed_kt = std::hypot(h.velocity_ned_mps[0], h.velocity_ned_mps[1]) * kKtPerMps;
  d.radar_height_ft = f.hud.radar_height_m * kFtPerM;
  d.altitude_ft = -h.position_ned_m[2] * kFtPerM;
  d.heading_deg = wrap360(h.yaw_rad * kDegPerRad);
  d.pitch_deg = h.pitch_rad * kDegPerRad;
  d.roll_deg = h.roll_rad * kDegPerRad;
  d.vertical_speed_fpm = -h.velocity_ned_mps[2] * kFtPerM * 60.0;
  // Heading rate from the body rates: psi_dot = (q sin phi + r cos phi) / cos theta.
  const double cth = std::cos(h.pitch_rad);
  if (std::abs(cth) > 1e-3) {
    d.turn_rate_dps = (h.omega_body_radps[1] * std::sin(h.roll_rad) + h.omega_body_radps[2] * std::cos(h.roll_rad)) /
                      cth * kDegPerRad;
  }
  const double fz = h.specific_force_body_mps2[2];
  d.slip_ball = std::abs(fz) > 0.1 ? std::clamp(h.specific_force_body_mps2[1] / -fz, -1.0, 1.0) : 0.0;
  d.torque_pct = f.hud.torque_fraction * 100.0;
  d.torque_limit_pct = (s.max_torque_fraction > 0.0 ? s.max_torque_fraction : 1.0) * 100.0;
  d.rotor_pct =
      s.heli.rotor_omega_nominal_radps > 0.0 ? h.rotor_omega_radps / s.heli.rotor_omega_nominal_radps * 100.0 : 0.0;
  // The spot relative to the CG, in the ship's horizontal axes.
  const Vec3 rel = vec_of(f.ship.spot_position_ned_m) - vec_of(h.position_ned_m);
  const double sy = f.ship.yaw_rad;
  d.spot_ahead_m = rel.x() * std::cos(sy) + rel.y() * std::sin(sy);
  d.spot_right_m = -rel.x() * std::sin(sy) + rel.y() * std::cos(sy);
  d.spot_distance_m = std::hypot(rel.x(), rel.y());
  d.spot_bearing_deg = wrap360(std::atan2(rel.y(), rel.x()) * kDegPerRad);
  d.spot_relative_bearing_deg = wrap180(d.spot_bearing_deg - d.heading_deg);
  // Closure: the helicopter's velocity relative to the spot, along the line to it.
  if (d.spot_distance_m > 0.1) {
    const Vec3 vrel = vec_of(h.velocity_ned_mps) - vec_of(f.ship.spot_velocity_ned_mps);
    d.closure_kt = (vrel.x() * rel.x() + vrel.y() * rel.y()) / d.spot_distance_m * kKtPerMps;
  }
  // The lowest wheel over the deck plane through the spot (the deck's normal from the ship's attitude).
  const Quat q_wb = quat_of(h.q_world_body), q_ws = quat_of(f.ship.q_world_ship);
  const Vec3 up_deck = q_ws * Vec3(0.0, 0.0, -1.0);
  double lowest = 1e9;
  const auto& n = s.heli.nose_gear_body_m;
  const auto& m = s.heli.main_gear_body_m;
  for (const Vec3& g : {vec_of(n), vec_of(m), Vec3(m[0], -m[1], m[2])}) {
    const Vec3 w = vec_of(h.position_ned_m) + q_wb * g - vec_of(f.ship.spot_position_ned_m);
    lowest = std::min(lowest, w.dot(up_deck));
  }
  d.wheels_over_deck_ft = lowest * kFtPerM;
  d.cue = f.hud.landing_cue;
  d.quiescent_s = f.hud.landing_period_remaining_s;
  d.on_deck = h.weight_on_wheels;
  return d;
}

}  // namespace hsim::viewer
