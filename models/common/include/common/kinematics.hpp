#pragma once
// Kinematic states exchanged between models: a rigid body (the helicopter's
// fuselage) and the ship's flight deck. Plain structs of fixed-size Eigen
// types; frames as in frames.hpp.
#include "common/frames.hpp"

namespace hsim::common {

using frames::Quat;
using frames::Vec3;

// A rigid body's pose and velocity at its reference point (the CG).
struct BodyKinematics {
  Vec3 position_ned_m = Vec3::Zero();
  Vec3 velocity_ned_mps = Vec3::Zero();
  Quat q_world_body = Quat::Identity();  // v_world = q_world_body * v_body
  Vec3 omega_body_radps = Vec3::Zero();  // angular velocity, body axes

  // World position and velocity of a point fixed in the body at r_body.
  Vec3 point_position_ned(const Vec3& r_body_m) const noexcept { return position_ned_m + q_world_body * r_body_m; }
  Vec3 point_velocity_ned(const Vec3& r_body_m) const noexcept {
    return velocity_ned_mps + q_world_body * omega_body_radps.cross(r_body_m);
  }
};

// The flight deck: a finite rectangle moving with the ship. The deck frame is
// FRD like the ship (x towards the bow, y starboard, z down, normal = -z),
// with its origin at the landing spot on the deck surface.
struct DeckState {
  Vec3 spot_position_ned_m = Vec3::Zero();  // landing spot, world
  Quat q_world_deck = Quat::Identity();     // deck attitude (= ship attitude)
  Vec3 spot_velocity_ned_mps = Vec3::Zero();
  Vec3 spot_acceleration_ned_mps2 = Vec3::Zero();
  Vec3 omega_world_radps = Vec3::Zero();  // deck angular velocity, world axes
  // Deck rectangle in deck coordinates: x in [x_aft_m, x_fwd_m], y in
  // [-half_width_m, +half_width_m] (the spot need not be at the centre).
  double x_aft_m = -12.0;
  double x_fwd_m = 12.0;
  double half_width_m = 8.0;

  // World velocity of the deck material point at world position p.
  Vec3 velocity_at(const Vec3& p_ned_m) const noexcept {
    return spot_velocity_ned_mps + omega_world_radps.cross(p_ned_m - spot_position_ned_m);
  }
  // Deck coordinates of a world point.
  Vec3 to_deck(const Vec3& p_ned_m) const noexcept {
    return q_world_deck.conjugate() * (p_ned_m - spot_position_ned_m);
  }
  bool inside(const Vec3& p_deck_m) const noexcept {
    return p_deck_m.x() >= x_aft_m && p_deck_m.x() <= x_fwd_m && p_deck_m.y() >= -half_width_m &&
           p_deck_m.y() <= half_width_m;
  }
};

}  // namespace hsim::common
