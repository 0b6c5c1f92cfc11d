#include "airwake/ship_airwake.hpp"

#include <algorithm>
#include <cmath>

namespace hsim::airwake {

ShipAirwake::ShipAirwake(const Table& table, const TurbulenceBox* box, const Vec3& turbulence_origin_ship_m) noexcept
    : table_(table), box_(box), origin_turb_(turbulence_origin_ship_m) {
  at_ = table_.at_angle(0.0);
}

WindOverDeck wind_over_deck(double heading_rad, const Vec3& ship_velocity_ned, const Vec3& wind_ned) noexcept {
  // The air moves along U (-cos psi, -sin psi), in the ship's forward and
  // starboard axes, for a wind from psi off the bow.
  const double ch = std::cos(heading_rad), sh = std::sin(heading_rad);
  const double n = wind_ned.x() - ship_velocity_ned.x(), e = wind_ned.y() - ship_velocity_ned.y();
  const double fwd = ch * n + sh * e, stbd = -sh * n + ch * e;
  WindOverDeck w;
  w.speed = std::hypot(fwd, stbd);
  if (w.speed > 1e-9) w.from_rad = std::atan2(-stbd, -fwd);
  return w;
}

void ShipAirwake::update(const ShipFrame& ship, const Vec3& wind_ned_mps, double dt_s) noexcept {
  ship_ = ship;
  to_ship_ = ship.q_world_ship.conjugate().toRotationMatrix();
  wind_ = wind_ned_mps;
  ch_ = std::cos(ship.heading_rad);
  sh_ = std::sin(ship.heading_rad);
  // Below 1 mm/s the angle keeps its last value (the table's slice does not
  // jump when the wind over deck passes through calm).
  const WindOverDeck w = wind_over_deck(ship.heading_rad, ship.velocity_ned_mps, wind_ned_mps);
  wod_speed_ = w.speed;
  if (wod_speed_ > 1e-6) wod_from_ = w.from_rad;
  at_ = table_.at_angle(wod_from_);
  // How far the air has moved through the (periodic) box, kept within one
  // box length so that its rounding does not grow over hours.
  if (box_ != nullptr) {
    travel_m_ += wod_speed_ * dt_s;
    const double len = box_->length_x_m();
    if (travel_m_ >= len) travel_m_ -= len * std::floor(travel_m_ / len);
  }
}

Vec3 ShipAirwake::to_ship(const Vec3& p_ned_m) const noexcept { return to_ship_ * (p_ned_m - ship_.origin_ned_m); }

// The table's departure and the turbulence at a point, both in ship
// (yawed) axes and in m/s.
void ShipAirwake::parts_at(const Vec3& p_ned_m, Vec3& mean_ship, Vec3& turbulence_ship, Sample& s) const noexcept {
  const Vec3 p = to_ship(p_ned_m);
  s = table_.sample(at_, p);
  const double u = wod_speed_;
  mean_ship = u * s.velocity_perturbation;
  turbulence_ship = Vec3::Zero();
  if (box_ != nullptr && s.intensity > 0.0) {
    // The box's frame: x along the free stream (downstream), z down, origin
    // at the turning point, moved on by the air's travel.
    const Vec3& f = at_.free;
    const Vec3 rel = p - origin_turb_;
    const Vec3 xi(rel.x() * f.x() + rel.y() * f.y() - travel_m_, -rel.x() * f.y() + rel.y() * f.x(), rel.z());
    const Vec3 n = (u * s.intensity) * box_->sample(xi);
    // Back from the box's axes (e_f = f, e_l = (-f_y, f_x, 0), z) to the ship's.
    turbulence_ship = Vec3(n.x() * f.x() - n.y() * f.y(), n.x() * f.y() + n.y() * f.x(), n.z());
  }
}

Vec3 ShipAirwake::to_world(const Vec3& v_ship) const noexcept {
  return {ch_ * v_ship.x() - sh_ * v_ship.y(), sh_ * v_ship.x() + ch_ * v_ship.y(), v_ship.z()};
}

PointAir ShipAirwake::at(const Vec3& p_ned_m) const noexcept {
  Vec3 mean, turb;
  Sample s;
  parts_at(p_ned_m, mean, turb, s);
  PointAir r;
  r.mean_ned_mps = wind_ + to_world(mean);
  r.turbulence_ned_mps = to_world(turb);
  r.intensity = s.intensity;
  r.wake_weight = s.wake_weight;
  return r;
}

void ShipAirwake::velocity_ned(const Vec3* points_ned_m, Vec3* out_mps, std::size_t n) const noexcept {
  for (std::size_t i = 0; i < n; ++i) {
    Vec3 mean, turb;
    Sample s;
    parts_at(points_ned_m[i], mean, turb, s);
    out_mps[i] = wind_ + to_world(mean + turb);
  }
}

}  // namespace hsim::airwake
