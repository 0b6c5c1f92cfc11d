// A parked aircraft on a moving deck: no creep, no chatter, sliding past the
// friction cone, rolling along the wheels but not across them.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "support.hpp"

namespace hsim::contact::test {
namespace {

constexpr double kDt = 2.6e-3;
constexpr double kPi = std::numbers::pi;

// Deck rolling about the ship's x axis through a roll centre arm_m below the
// landing spot and heaving, both sinusoidal with amplitudes ramped in over
// the first period (phi = A f(t) sin(w t), f = t / ramp up to 1).
struct MovingDeck {
  double roll_amp_rad = 0.0;
  double heave_amp_m = 0.0;
  double period_s = 10.0;
  double ramp_s = 10.0;
  double arm_m = 10.0;
  double static_roll_rad = 0.0;  // constant part of the roll angle
  double roll_rate_radps = 0.0;  // linear roll ramp (tilt test)
  double pitch_rad = 0.0;        // constant pitch (rolling test)

  common::DeckState at(double t) const {
    const double w = 2.0 * kPi / period_s;
    const double f = t < ramp_s ? t / ramp_s : 1.0;
    const double fd = t < ramp_s ? 1.0 / ramp_s : 0.0;
    const double sn = std::sin(w * t), cs = std::cos(w * t);
    const double phi = roll_amp_rad * f * sn + static_roll_rad + roll_rate_radps * t;
    const double phid = roll_amp_rad * (fd * sn + f * w * cs) + roll_rate_radps;
    const double phidd = roll_amp_rad * (2.0 * fd * w * cs - f * w * w * sn);
    const double zh = heave_amp_m * f * sn;
    const double zhd = heave_amp_m * (fd * sn + f * w * cs);
    const double zhdd = heave_amp_m * (2.0 * fd * w * cs - f * w * w * sn);
    common::DeckState d = still_deck();
    const Quat q_roll(Eigen::AngleAxisd(phi, Vec3::UnitX()));
    d.q_world_deck = q_roll * Quat(Eigen::AngleAxisd(pitch_rad, Vec3::UnitY()));
    const Vec3 centre(0.0, 0.0, arm_m + zh);
    const Vec3 r = q_roll * Vec3(0.0, 0.0, -arm_m);
    const Vec3 om(phid, 0.0, 0.0), al(phidd, 0.0, 0.0);
    d.spot_position_ned_m = centre + r;
    d.omega_world_radps = om;
    d.spot_velocity_ned_mps = Vec3(0.0, 0.0, zhd) + om.cross(r);
    d.spot_acceleration_ned_mps2 = Vec3(0.0, 0.0, zhdd) + al.cross(r) + om.cross(om.cross(r));
    return d;
  }
};

struct Parked {
  ContactModel model{example_legs()};
  RigidBody body = aw101_like_body();
  ContactState state;
  ContactResult last;

  // Places the aircraft on the deck at t = 0 (attitude of the deck) and lets
  // it settle on the deck held still at that pose.
  explicit Parked(const MovingDeck& deck) {
    const common::DeckState d0 = deck.at(0.0);
    common::DeckState held = d0;
    held.spot_velocity_ned_mps.setZero();
    held.spot_acceleration_ned_mps2.setZero();
    held.omega_world_radps.setZero();
    body.s.q_world_body = d0.q_world_deck;
    body.s.position_ned_m = d0.spot_position_ned_m + d0.q_world_deck * Vec3(0.0, 0.0, resting_cg_z(model, 1));
    for (int k = 0; k < static_cast<int>(4.0 / kDt); ++k) step(held);
  }
  void step(const common::DeckState& d) {
    last = model.evaluate(state, body.s, d, Surface{}, kDt);
    ASSERT_EQ(last.status, ContactStatus::kOk);
    body.step(last, kDt);
  }
  Vec3 cg_in_deck(const common::DeckState& d) const { return d.to_deck(body.s.position_ned_m); }
};

// Deck rolling +-3 deg and heaving +-1.5 m at 10 s periods (sea state 5
// frigate motion, seed paper section 3). Acceptance: no creep beyond 5 cm in
// 60 s; no chatter while inside the friction cone: every leg stays loaded
// and stuck on every step, and the lateral force on a leg changes sign only
// as the deck's roll reverses (at most twice per period, +2 for the ends).
TEST(ContactDeckMotion, ParkedOnRollingHeavingDeckNeitherCreepsNorChatters) {
  MovingDeck deck;
  deck.roll_amp_rad = 3.0 * kPi / 180.0;
  deck.heave_amp_m = 1.5;
  Parked p(deck);
  double t = 0.0;
  for (; t < deck.ramp_s; t += kDt) p.step(deck.at(t));

  const Vec3 start = p.cg_in_deck(deck.at(t));
  std::array<int, kMaxLegs> sign_changes{};
  std::array<double, kMaxLegs> last_lateral{};
  double max_phase_drift_m = 0.0;
  int next_sample = 1;
  const double t0 = t;
  bool always_loaded = true, never_slipped = true;
  for (; t < t0 + 60.0; t += kDt) {
    const common::DeckState d = deck.at(t);
    p.step(d);
    const Vec3 lateral_axis = d.q_world_deck * Vec3::UnitY();
    for (std::size_t i = 0; i < p.model.leg_count(); ++i) {
      const LegResult& lr = p.last.legs[i];
      if (!(lr.in_contact && lr.normal_force_N > 0.0)) always_loaded = false;
      if (lr.slipping) never_slipped = false;
      const double lat = lr.force_world_N.dot(lateral_axis);
      if (last_lateral[i] != 0.0 && lat * last_lateral[i] < 0.0) ++sign_changes[i];
      last_lateral[i] = lat;
    }
    // Same phase of the deck cycle as the start: the elastic lean repeats,
    // what remains is creep.
    if (t + kDt >= t0 + next_sample * deck.period_s) {
      const Vec3 now = p.cg_in_deck(deck.at(t + kDt));
      max_phase_drift_m = std::max(max_phase_drift_m, std::hypot(now.x() - start.x(), now.y() - start.y()));
      ++next_sample;
    }
  }
  EXPECT_TRUE(always_loaded);
  EXPECT_TRUE(never_slipped);
  EXPECT_LT(max_phase_drift_m, 0.05);
  RecordProperty("creep_m", std::to_string(max_phase_drift_m));
  std::printf("creep over 60 s (same-phase samples): %.2e m; lateral force sign changes per leg:", max_phase_drift_m);
  for (std::size_t i = 0; i < p.model.leg_count(); ++i) {
    std::printf(" %d", sign_changes[i]);
    EXPECT_LE(sign_changes[i], 2 * 6 + 2) << p.model.leg(i).name;
  }
  std::printf("\n");
}

// Tilting the deck slowly (1 deg/s) across the aircraft: it holds while
// tan(phi) < mu_side and slides when the cone is exceeded, at
// phi = atan(0.6) = 30.96 deg (uniform Coulomb limit; load transfer between
// the legs does not change it). Tolerance 1 deg for the ramp dynamics.
TEST(ContactDeckMotion, SlidesWhenTiltExceedsFrictionCone) {
  MovingDeck deck;
  deck.roll_rate_radps = 1.0 * kPi / 180.0;
  deck.arm_m = 0.0;
  Parked p(deck);
  const double mu = p.model.leg(1).side_friction;
  const double phi_cone = std::atan(mu);
  double phi_slide = -1.0;
  const Vec3 start = p.cg_in_deck(deck.at(0.0));
  double drift_before_m = 0.0;
  for (double t = 0.0; t < 40.0; t += kDt) {
    const common::DeckState d = deck.at(t);
    p.step(d);
    const double phi = deck.roll_rate_radps * t;
    const Vec3 v_rel =
        d.q_world_deck.conjugate() * (p.body.s.velocity_ned_mps - d.velocity_at(p.body.s.position_ned_m));
    if (phi < phi_cone - 3.0 * kPi / 180.0) {
      const Vec3 c = p.cg_in_deck(d);
      drift_before_m = std::max(drift_before_m, std::abs(c.y() - start.y()));
    }
    if (std::abs(v_rel.y()) > 0.05) {
      phi_slide = phi;
      break;
    }
  }
  ASSERT_GT(phi_slide, 0.0) << "never slid";
  EXPECT_NEAR(phi_slide * 180.0 / kPi, phi_cone * 180.0 / kPi, 1.0);
  // Before the cone only the elastic tyre/bristle deflection and the lean on
  // the oleos move the CG (bristle limit mu W_leg / k_t = 9.4 cm on a main).
  EXPECT_LT(drift_before_m, 0.25);
  std::printf("slide at %.2f deg (atan(mu) = %.2f deg); CG shift before: %.3f m\n", phi_slide * 180.0 / kPi,
              phi_cone * 180.0 / kPi, drift_before_m);
}

// Wheels roll forward and resist sideways. Brakes released on a deck pitched
// 3 deg nose-down, the aircraft rolls forward with a = g (sin t - mu_r cos t)
// (all legs mu_r = 0.02): 3.97 m in the first 5 s after release; while on a
// deck rolled 3 deg it does not move sideways (mu_side = 0.6).
TEST(ContactDeckMotion, RollsAlongWheelsButNotAcross) {
  const double theta = 3.0 * kPi / 180.0;
  {
    MovingDeck deck;
    deck.pitch_rad = -theta;  // nose down
    Parked p(deck);           // settled with the brakes on: held
    const common::DeckState d = deck.at(0.0);
    const Vec3 start = p.cg_in_deck(d);
    p.state.brakes_on = false;
    const double T = 5.0;
    for (double t = 0.0; t < T; t += kDt) p.step(d);
    const double expected = 0.5 * kG * (std::sin(theta) - 0.02 * std::cos(theta)) * T * T;
    const double moved = p.cg_in_deck(d).x() - start.x();
    EXPECT_NEAR(moved / expected, 1.0, 0.05) << moved << " m vs " << expected;
  }
  {
    MovingDeck deck;
    deck.static_roll_rad = theta;
    deck.arm_m = 0.0;
    Parked p(deck);
    const common::DeckState d = deck.at(0.0);
    const Vec3 start = p.cg_in_deck(d);
    p.state.brakes_on = false;
    for (double t = 0.0; t < 5.0; t += kDt) p.step(d);
    EXPECT_LT(std::abs(p.cg_in_deck(d).y() - start.y()), 0.005);
  }
}

}  // namespace
}  // namespace hsim::contact::test
