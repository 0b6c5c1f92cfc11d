// Geometry relative to the ship on hand-made states with closed-form answers.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "common/units.hpp"
#include "mission/ship_relative.hpp"

namespace {
using namespace hsim;
using frames::Quat;
using frames::Vec3;

// A ship heading east (090) at 5 m/s, its landing spot 40 m aft of the
// reference point and 6 m above the waterline, a level calm deck.
struct Scene {
  ship::ShipState ship;
  common::DeckState deck;
  Vec3 spot_ship{-40.0, 0.0, -6.0};
  Scene() {
    ship.north_m = 100.0;
    ship.east_m = 200.0;
    ship.heading_rad = std::numbers::pi / 2;
    ship.u_mps = 5.0;
    const Quat qh(Eigen::AngleAxisd(ship.heading_rad, Vec3::UnitZ()));
    deck.q_world_deck = qh;
    deck.spot_position_ned_m = Vec3(ship.north_m, ship.east_m, 0.0) + qh * spot_ship;
    deck.spot_velocity_ned_mps = qh * Vec3(5.0, 0.0, 0.0);
  }
};
}  // namespace

TEST(ShipRelative, AHoverAsternOfTheSpotOnACalmShip) {
  const Scene sc;
  // 20 m astern of the spot (west of it), 3 m to port (north), 10 m above,
  // flying with the ship.
  common::BodyKinematics b;
  b.position_ned_m = sc.deck.spot_position_ned_m + Vec3(3.0, -20.0, -10.0);
  b.velocity_ned_mps = Vec3(0.0, 5.0, 0.0);
  const std::array<Vec3, 2> wheels{Vec3(2.0, 0.0, 1.5), Vec3(-8.0, 0.0, 2.0)};
  const mission::ShipRelative r = mission::ship_relative(b, sc.deck, sc.ship, sc.spot_ship, wheels);
  EXPECT_NEAR(r.rel_pos_m.x(), -20.0, 1e-9);
  EXPECT_NEAR(r.rel_pos_m.y(), -3.0, 1e-9);
  EXPECT_NEAR(r.rel_pos_m.z(), -10.0, 1e-9);
  EXPECT_NEAR(r.rel_vel_mps.norm(), 0.0, 1e-9);
  EXPECT_NEAR(r.wheel_height_over_deck_m, 8.0, 1e-9);  // the lower wheel, 2 m below the CG
  // On a calm ship the mean deck is the deck.
  EXPECT_NEAR((r.mean_rel_pos_m - r.rel_pos_m).norm(), 0.0, 1e-9);
  EXPECT_NEAR(r.mean_rel_vel_mps.norm(), 0.0, 1e-9);
  EXPECT_NEAR(r.wheel_height_over_mean_deck_m, 8.0, 1e-9);
}

TEST(ShipRelative, TheMeanDeckIgnoresTheWaveMotionAndTheTurnMovesTheSpot) {
  Scene sc;
  // The deck heaved 1.5 m up and rolled (wave frequency); the ship turns at
  // 0.02 rad/s, so the spot 40 m aft moves sideways at 0.8 m/s.
  sc.deck.spot_position_ned_m.z() -= 1.5;
  sc.deck.q_world_deck = sc.deck.q_world_deck * Quat(Eigen::AngleAxisd(0.05, Vec3::UnitX()));
  sc.ship.r_radps = 0.02;
  common::BodyKinematics b;
  b.position_ned_m = Vec3(sc.ship.north_m, sc.ship.east_m - 40.0, -16.0);  // over the calm spot, 10 m up
  b.velocity_ned_mps = Vec3(0.0, 5.0, 0.0);
  const std::array<Vec3, 1> wheel{Vec3(0.0, 0.0, 0.0)};
  const mission::ShipRelative r = mission::ship_relative(b, sc.deck, sc.ship, sc.spot_ship, wheel);
  EXPECT_NEAR(r.mean_rel_pos_m.norm(), 10.0, 1e-9);
  EXPECT_NEAR(r.wheel_height_over_mean_deck_m, 10.0, 1e-9);
  EXPECT_NEAR(r.rel_pos_m.z(), -8.5, 1e-9);  // to the heaved spot
  // Ship velocity at the spot: 5 m/s ahead plus r x arm = 0.02 * 40 m to port.
  EXPECT_NEAR(r.mean_rel_vel_mps.x(), 0.0, 1e-9);
  EXPECT_NEAR(r.mean_rel_vel_mps.y(), 0.8, 1e-9);
}

TEST(ShipRelative, TheSurfaceBelowTheHubIsTheDeckOnlyOverIt) {
  const Scene sc;
  const Vec3 over = sc.deck.spot_position_ned_m + Vec3(0.0, 0.0, -12.0);
  const mission::SurfaceBelow a = mission::surface_below(over, sc.deck);
  EXPECT_TRUE(a.over_deck);
  EXPECT_NEAR(a.radar_height_m, 12.0, 1e-9);
  const Vec3 beside = sc.deck.spot_position_ned_m + Vec3(30.0, 0.0, -12.0);  // 30 m to port: off the deck
  const mission::SurfaceBelow b = mission::surface_below(beside, sc.deck);
  EXPECT_FALSE(b.over_deck);
  EXPECT_NEAR(b.radar_height_m, 18.0, 1e-9);  // over the sea: the deck is 6 m above it
}

TEST(ShipRelative, WindFromTheNorthBlowsSouth) {
  const Vec3 w = mission::wind_ned_mps(0.0, 20.0);
  EXPECT_NEAR(w.x(), -units::kt_to_mps(20.0), 1e-12);
  EXPECT_NEAR(w.y(), 0.0, 1e-12);
  const Vec3 e = mission::wind_ned_mps(90.0, 10.0);  // from the east: towards the west
  EXPECT_NEAR(e.x(), 0.0, 1e-12);
  EXPECT_NEAR(e.y(), -units::kt_to_mps(10.0), 1e-12);
  EXPECT_EQ(e.z(), 0.0);
}
