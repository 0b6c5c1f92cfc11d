#pragma once
// The air over and behind a ship, where a flight model's parts are: the
// true wind, plus the airwake table's departure from the free stream scaled
// by the wind over deck's speed, plus turbulence whose intensity is the
// table's, drawn from frozen von Karman boxes convected with the wind over
// deck. Set once per step (update), read by the flight model at each of its
// parts (common::AirField).
#include <cstddef>

#include "airwake/table.hpp"
#include "airwake/turbulence.hpp"
#include "common/air_field.hpp"

namespace hsim::airwake {

// The ship at this step.
struct ShipFrame {
  Vec3 origin_ned_m = Vec3::Zero();                      // the ship's reference point (midship, waterline), world
  frames::Quat q_world_ship = frames::Quat::Identity();  // its attitude: the table moves with the ship's pose
  double heading_rad = 0.0;                              // low-frequency heading: the table's velocities turn with it
  Vec3 velocity_ned_mps = Vec3::Zero();  // low-frequency velocity: the wind over deck is the wind minus it
};

// The wind over deck: the true wind less the ship's velocity, in the ship's
// horizontal axes, as a speed and the angle it comes from, off the bow and
// positive from starboard, in (-pi, pi] (0 when there is none). The speed
// is in the units of the two velocities. The field's own (update), the one
// `hsim airwake` draws and the one a campaign's map is laid out by.
struct WindOverDeck {
  double speed = 0.0;
  double from_rad = 0.0;
};
WindOverDeck wind_over_deck(double heading_rad, const Vec3& ship_velocity_ned, const Vec3& wind_ned) noexcept;

// What the field is at one point, split (for plots, logs and tests).
struct PointAir {
  Vec3 mean_ned_mps = Vec3::Zero();  // the wind plus the wake's mean perturbation
  Vec3 turbulence_ned_mps = Vec3::Zero();
  double intensity = 0.0;    // sigma / U there
  double wake_weight = 0.0;  // Sample::wake_weight
};

class ShipAirwake final : public common::AirField {
 public:
  // `table` and `box` outlive the field. `box`: the turbulence, scaled at
  // each point by the table's intensity there (null: none).
  // `turbulence_origin_ship_m`: the point the box turns about when the wind
  // over deck changes direction (the landing spot).
  ShipAirwake(const Table& table, const TurbulenceBox* box, const Vec3& turbulence_origin_ship_m) noexcept;

  // Once per step, before the flight model's: the ship, the true wind
  // (world, air velocity), and the step over which the turbulence moves on
  // with the air. No allocation.
  void update(const ShipFrame& ship, const Vec3& wind_ned_mps, double dt_s) noexcept;

  void velocity_ned(const Vec3* points_ned_m, Vec3* out_mps, std::size_t n) const noexcept override;
  PointAir at(const Vec3& p_ned_m) const noexcept;

  double wod_speed_mps() const noexcept { return wod_speed_; }
  double wod_from_rad() const noexcept { return wod_from_; }  // from the bow, positive from starboard
  Vec3 to_ship(const Vec3& p_ned_m) const noexcept;           // ship axes of a world point
  const Table& table() const noexcept { return table_; }

 private:
  void parts_at(const Vec3& p_ned_m, Vec3& mean_ship, Vec3& turbulence_ship, Sample& s) const noexcept;
  Vec3 to_world(const Vec3& v_ship) const noexcept;

  const Table& table_;
  const TurbulenceBox* box_;
  Vec3 origin_turb_;
  ShipFrame ship_;
  Eigen::Matrix3d to_ship_ = Eigen::Matrix3d::Identity();  // world -> ship axes
  Vec3 wind_ = Vec3::Zero();
  double wod_speed_ = 0.0, wod_from_ = 0.0;
  Table::AtAngle at_;
  double ch_ = 1.0, sh_ = 0.0;  // heading's cos and sin
  double travel_m_ = 0.0;       // how far the air has moved through the box (within its length)
};

}  // namespace hsim::airwake
