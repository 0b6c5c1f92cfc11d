#pragma once
// Where the aircraft is relative to the ship: the landing spot of the moving
// deck, the spot of the ship's calm-water (low-frequency) pose that a pilot
// station-keeps on, the wheels' heights over both, and the surface under the
// main-rotor hub that sets the ground effect. Ship heading axes: x to the
// bow, y to starboard, z down (level).
#include <array>
#include <cstddef>
#include <span>

#include "common/frames.hpp"
#include "common/kinematics.hpp"
#include "ship/ship_model.hpp"

namespace hsim::mission {

struct ShipRelative {
  frames::Vec3 rel_pos_m = frames::Vec3::Zero();       // CG - landing spot of the moving deck
  frames::Vec3 rel_vel_mps = frames::Vec3::Zero();     // CG velocity - the deck's at the CG
  double wheel_height_over_deck_m = 0.0;               // lowest wheel over the moving deck
  frames::Vec3 mean_rel_pos_m = frames::Vec3::Zero();  // CG - spot of the calm-water ship
  frames::Vec3 mean_rel_vel_mps = frames::Vec3::Zero();
  double wheel_height_over_mean_deck_m = 0.0;
};

// `spot_ship_m`: the landing spot in ship axes (config/ship); `wheels_body_m`:
// the wheel positions in body axes.
ShipRelative ship_relative(const common::BodyKinematics& body, const common::DeckState& deck,
                           const ship::ShipState& ship, const frames::Vec3& spot_ship_m,
                           std::span<const frames::Vec3> wheels_body_m) noexcept;

// The surface under the hub: the deck while the hub is over the deck
// rectangle, else the mean sea surface. Radar height is the hub's above it.
struct SurfaceBelow {
  bool over_deck = false;
  double radar_height_m = 0.0;
};
SurfaceBelow surface_below(const frames::Vec3& hub_ned_m, const common::DeckState& deck) noexcept;

// The horizontal wind vector (world NED, m/s) of a wind blowing from
// `from_deg` (true, clockwise from north) at `speed_kt`.
frames::Vec3 wind_ned_mps(double from_deg, double speed_kt) noexcept;

}  // namespace hsim::mission
