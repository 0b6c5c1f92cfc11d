#include "mission/ship_relative.hpp"

#include <algorithm>
#include <cmath>

#include "common/units.hpp"

namespace hsim::mission {

using frames::Quat;
using frames::Vec3;

ShipRelative ship_relative(const common::BodyKinematics& b, const common::DeckState& deck, const ship::ShipState& ss,
                           const Vec3& spot_ship_m, std::span<const Vec3> wheels_body_m) noexcept {
  ShipRelative r;
  const Quat qh(Eigen::AngleAxisd(ss.heading_rad, Vec3::UnitZ()));
  r.rel_pos_m = qh.conjugate() * (b.position_ned_m - deck.spot_position_ned_m);
  r.rel_vel_mps = qh.conjugate() * (b.velocity_ned_mps - deck.velocity_at(b.position_ned_m));
  double lowest = 1e9;
  for (const Vec3& w : wheels_body_m) lowest = std::min(lowest, -deck.to_deck(b.point_position_ned(w)).z());
  r.wheel_height_over_deck_m = lowest;
  // The spot of the calm-water ship: low-frequency position and heading only.
  const Vec3 arm = qh * Vec3(spot_ship_m.x(), spot_ship_m.y(), 0.0);
  const Vec3 mean_spot(ss.north_m + arm.x(), ss.east_m + arm.y(), spot_ship_m.z());
  const Vec3 ship_vel = qh * Vec3(ss.u_mps, ss.v_mps, 0.0) + Vec3(0.0, 0.0, ss.r_radps).cross(arm);
  r.mean_rel_pos_m = qh.conjugate() * (b.position_ned_m - mean_spot);
  r.mean_rel_vel_mps = qh.conjugate() * (b.velocity_ned_mps - ship_vel);
  double lowest_mean = 1e9;
  for (const Vec3& w : wheels_body_m) lowest_mean = std::min(lowest_mean, mean_spot.z() - b.point_position_ned(w).z());
  r.wheel_height_over_mean_deck_m = lowest_mean;
  return r;
}

SurfaceBelow surface_below(const Vec3& hub_ned_m, const common::DeckState& deck) noexcept {
  const Vec3 hub_deck = deck.to_deck(hub_ned_m);
  const bool over_deck = deck.inside(hub_deck);
  return {over_deck, over_deck ? -hub_deck.z() : -hub_ned_m.z()};
}

Vec3 wind_ned_mps(double from_deg, double speed_kt) noexcept {
  const double from = units::deg_to_rad(from_deg);
  const double wind = units::kt_to_mps(speed_kt);
  return {-wind * std::cos(from), -wind * std::sin(from), 0.0};
}

}  // namespace hsim::mission
