#pragma once
// Landing metrics computed by the contact model's users from its outputs:
// feed LandingTracker::update() once per step with the step's ContactResult
// and the states it was computed from.
#include <array>
#include <cstddef>
#include <type_traits>

#include "common/kinematics.hpp"
#include "contact/contact_model.hpp"

namespace hsim::contact {

struct LegTouchdown {
  bool touched = false;
  double time_s = 0.0;                // first contact of this leg
  double sink_speed_mps = 0.0;        // approach speed along the surface normal (deck-relative)
  double horizontal_speed_mps = 0.0;  // in-plane speed relative to the surface at touchdown
  double peak_normal_load_N = 0.0;    // over the whole run after touchdown
};

struct LandingMetrics {
  bool touched_down = false;
  SurfaceKind surface = SurfaceKind::kNone;  // what the first leg touched
  double touchdown_time_s = 0.0;
  std::size_t leg_count = 0;
  std::array<LegTouchdown, kMaxLegs> legs{};
  // CG in deck coordinates (x fwd, y stbd, z down from the landing spot) at touchdown.
  double x_from_spot_m = 0.0;
  double y_from_spot_m = 0.0;
  double z_from_spot_m = 0.0;
  // Attitude relative to the deck at touchdown (3-2-1 Euler of q_deck^-1 q_body).
  double roll_rel_deck_rad = 0.0;
  double pitch_rel_deck_rad = 0.0;
  double yaw_rel_deck_rad = 0.0;
  double peak_leg_load_N = 0.0;  // max over legs
  std::size_t bounces = 0;       // times every leg left contact after touchdown
  bool ditched = false;          // a leg touched the sea
  bool stayed_on_deck = false;   // touched the deck first, never the land/sea afterwards, and never
                                 // airborne with the CG outside the deck rectangle
};
static_assert(std::is_trivially_copyable_v<LandingMetrics>);

class LandingTracker {
 public:
  void reset() noexcept {
    m_ = LandingMetrics{};
    airborne_ = true;
  }
  // time_s: the start of the step the result belongs to.
  void update(double time_s, const ContactResult& result, const common::BodyKinematics& body,
              const common::DeckState& deck) noexcept;
  const LandingMetrics& metrics() const noexcept { return m_; }

 private:
  LandingMetrics m_{};
  bool airborne_ = true;
};

}  // namespace hsim::contact
