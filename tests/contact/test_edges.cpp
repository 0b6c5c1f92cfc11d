// Asymmetric touchdown, deck edge, rising deck, initial penetration, sea
// surface, non-finite input, ship reaction, allocation, landing metrics.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <numbers>

#include "contact/landing_metrics.hpp"
#include "rt/alloc_counter.hpp"
#include "support.hpp"

namespace hsim::contact::test {
namespace {

constexpr double kDt = 2.6e-3;
constexpr double kPi = std::numbers::pi;

std::vector<LegParams> frictionless_elastic_legs() {
  auto legs = example_legs();
  for (auto& l : legs) {
    l.restitution = 1.0;
    l.rolling_friction = l.braked_friction = l.side_friction = 0.0;
  }
  return legs;
}

// One main wheel first: the aircraft, rolled 3 deg right wing down, moves
// down at 0.5 m/s onto a level deck (no gravity: the impact alone). Hand
// calculation: the right main wheel sees the effective mass
// 1 / m_eff = 1 / m + u^T I_world^-1 u, u = r x n (r the wheel from the CG,
// n the deck normal), so an elastic Hertz impact peaks at
// F = K d^1.5, d = (5 m_eff v^2 / (4 K))^0.4, and the roll moment at the CG is
// the x component of r_body x F_body. Tolerance 3 %: the attitude changes a
// little during the impact (the hand calculation freezes it). At 1 m/s the
// left wheel touches before the right one's peak, so 0.5 m/s is used.
TEST(ContactEdges, AsymmetricTouchdownRollMomentMatchesHandCalculation) {
  const ContactModel model(frictionless_elastic_legs());
  RigidBody b = aw101_like_body();
  b.gravity = false;
  b.s.q_world_body = frames::quat_from_euler({3.0 * kPi / 180.0, 0.0, 0.0});
  const LegParams& right = model.leg(2);
  ASSERT_EQ(right.name, "main_right");
  const Vec3 r_w = b.s.q_world_body * right.position_body_m;
  b.s.position_ned_m = Vec3(0.0, 0.0, -r_w.z() - 0.005);  // right wheel 5 mm above the deck
  const double v = 0.5;
  b.s.velocity_ned_mps = Vec3(0.0, 0.0, v);

  const Mat3 R = b.s.q_world_body.toRotationMatrix();
  const Mat3 I_world = R * b.inertia_kgm2 * R.transpose();
  const Vec3 n_up(0.0, 0.0, -1.0);
  const Vec3 u = r_w.cross(n_up);
  const double m_eff = 1.0 / (1.0 / b.mass_kg + u.dot(I_world.inverse() * u));
  const double d = std::pow(5.0 * m_eff * v * v / (4.0 * right.stiffness_N_per_m1p5), 0.4);
  const double f_peak = right.stiffness_N_per_m1p5 * std::pow(d, 1.5);
  const Vec3 m_hand = right.position_body_m.cross(R.transpose() * (n_up * f_peak));

  ContactState st;
  double peak_roll_Nm = 0.0;
  bool past_peak = false;  // the right wheel's moment rose and fell before another wheel touched
  for (int k = 0; k < 2000; ++k) {
    const ContactResult r = model.evaluate(st, b.s, still_deck(), Surface{}, kDt);
    if (r.legs[0].in_contact || r.legs[1].in_contact) break;
    if (std::abs(r.moment_body_Nm.x()) >= std::abs(peak_roll_Nm))
      peak_roll_Nm = r.moment_body_Nm.x();
    else if (r.legs[2].in_contact)
      past_peak = true;
    // Moment = sum of r x F of the per-leg forces, in body axes.
    Vec3 m_sum = Vec3::Zero();
    for (std::size_t i = 0; i < 3; ++i) {
      m_sum += model.leg(i).position_body_m.cross(b.s.q_world_body.conjugate() * r.legs[i].force_world_N);
    }
    EXPECT_LT((m_sum - r.moment_body_Nm).norm(), 1e-6 * (1.0 + m_sum.norm()));
    b.step(r, kDt);
    if (past_peak) break;
  }
  EXPECT_TRUE(past_peak);
  EXPECT_LT(m_hand.x(), 0.0);  // right wheel pushed up: rolls left wing down
  EXPECT_NEAR(peak_roll_Nm / m_hand.x(), 1.0, 0.03) << peak_roll_Nm << " vs " << m_hand.x();
  std::printf("peak roll moment %.0f N m, hand calculation %.0f N m (m_eff %.0f kg, F %.0f N)\n", peak_roll_Nm,
              m_hand.x(), m_eff, f_peak);
}

// A wheel 5 cm inside the deck's forward edge lands and stays; 5 cm outside
// it misses the deck, falls 8 m and touches the sea: a ditching.
TEST(ContactEdges, WheelAtDeckEdgeAndSea) {
  for (double x : {11.95, 12.05}) {
    const LegParams leg = point_leg(0.3, Hysteresis::kExact);
    const ContactModel model({leg});
    RigidBody b;
    b.mass_kg = leg.static_load_N / kG;
    b.s.position_ned_m = Vec3(x, 0.0, -0.5);
    common::DeckState deck = still_deck();
    const Surface sea{SurfaceKind::kSea, 8.0};  // sea 8 m below the deck
    ContactState st;
    LandingTracker tracker;
    ContactResult r;
    for (int k = 0; k < static_cast<int>(4.0 / kDt); ++k) {
      r = model.evaluate(st, b.s, deck, sea, kDt);
      tracker.update(k * kDt, r, b.s, deck);
      b.step(r, kDt);
    }
    const LandingMetrics& m = tracker.metrics();
    if (x < deck.x_fwd_m) {
      EXPECT_EQ(r.legs[0].on, SurfaceKind::kDeck);
      EXPECT_NEAR(b.s.position_ned_m.z(), leg.static_deflection_m(), 0.01);
      EXPECT_TRUE(m.stayed_on_deck);
      EXPECT_FALSE(m.ditched);
    } else {
      EXPECT_EQ(r.legs[0].on, SurfaceKind::kSea);
      EXPECT_TRUE(r.ditching);
      EXPECT_TRUE(m.ditched);
      EXPECT_FALSE(m.stayed_on_deck);
      EXPECT_EQ(m.surface, SurfaceKind::kSea);
      // Fell 8.5 m: touchdown speed sqrt(2 g h) within a step's gravity.
      EXPECT_NEAR(m.legs[0].sink_speed_mps, std::sqrt(2.0 * kG * 8.5), kG * kDt * 1.5);
    }
  }
}

// Land is a contact surface like the deck but not a ditching: a leg dropped
// beside the ship onto ground at 3 m elevation settles at its static
// deflection below z = -3 m and counts as on land.
TEST(ContactEdges, LandSurfaceIsNotADitching) {
  const LegParams leg = point_leg(0.3, Hysteresis::kExact);
  const ContactModel model({leg});
  RigidBody b;
  b.mass_kg = leg.static_load_N / kG;
  b.s.position_ned_m = Vec3(100.0, 0.0, -3.5);  // far from the deck rectangle
  const Surface land{SurfaceKind::kLand, -3.0};
  ContactState st;
  LandingTracker tracker;
  ContactResult r;
  for (int k = 0; k < static_cast<int>(4.0 / kDt); ++k) {
    r = model.evaluate(st, b.s, still_deck(), land, kDt);
    tracker.update(k * kDt, r, b.s, still_deck());
    b.step(r, kDt);
  }
  EXPECT_EQ(r.legs_on_land, 1u);
  EXPECT_FALSE(r.ditching);
  EXPECT_EQ(tracker.metrics().surface, SurfaceKind::kLand);
  EXPECT_FALSE(tracker.metrics().ditched);
  EXPECT_FALSE(tracker.metrics().stayed_on_deck);
  EXPECT_NEAR(b.s.position_ned_m.z() - (-3.0), leg.static_deflection_m(), 0.01);
}

// The deck moving up at 1 m/s into a hovering aircraft (thrust = weight).
// In the deck's frame (uniform motion, so inertial) this is a 1 m/s impact
// with no net external force: the aircraft leaves upwards at (1 + c_r) m/s.
// The latched approach speed is the deck's 1 m/s; the force never pulls.
TEST(ContactEdges, DeckRisingIntoHoveringAircraft) {
  const double cr = 0.5;
  const LegParams leg = point_leg(cr, Hysteresis::kExact);
  const ContactModel model({leg});
  RigidBody b;
  b.mass_kg = leg.static_load_N / kG;
  b.applied_force_world_N = Vec3(0.0, 0.0, -b.mass_kg * kG);
  b.s.position_ned_m = Vec3(0.0, 0.0, 0.0);
  common::DeckState deck = still_deck();
  deck.spot_velocity_ned_mps = Vec3(0.0, 0.0, -1.0);
  ContactState st;
  bool touched = false;
  double latched = 0.0;
  for (int k = 0; k < 4000; ++k) {
    deck.spot_position_ned_m = Vec3(0.0, 0.0, 0.2 - 1.0 * k * kDt);
    const ContactResult r = model.evaluate(st, b.s, deck, Surface{}, kDt);
    ASSERT_GE(r.legs[0].normal_force_N, 0.0);
    if (r.legs[0].in_contact) {
      touched = true;
      latched = st.legs[0].impact_speed_mps;
    }
    b.step(r, kDt);
    if (touched && !r.legs[0].in_contact) break;
  }
  ASSERT_TRUE(touched);
  EXPECT_NEAR(latched, 1.0, 1e-9);
  EXPECT_NEAR(-b.s.velocity_ned_mps.z() / (1.0 + cr), 1.0, 0.05);
}

// A scenario that starts the aircraft 0.3 m too low (wheels 0.42-0.45 m
// into the deck). Without the recovery the first step would give
// K d^1.5 = 5.4 x the static load on a main leg. With it, an initial
// penetration beyond the static deflection is taken as an offset that is
// bled off at initial_recovery_mps (0.1 m/s): loads stay near the static
// ones and the aircraft rises slowly to its resting height.
TEST(ContactEdges, InitialPenetrationRecoveredWithoutExplosiveForce) {
  const ContactModel model(example_legs());
  RigidBody b = aw101_like_body();
  b.s.position_ned_m = Vec3(0.0, 0.0, resting_cg_z(model, 1) + 0.3);
  const double k_main = model.leg(1).stiffness_N_per_m1p5;
  const double naive_N = k_main * std::pow(0.45, 1.5);
  EXPECT_GT(naive_N / model.leg(1).static_load_N, 5.0);
  ContactState st;
  double max_ratio = 0.0, max_up_mps = 0.0;
  for (int k = 0; k < static_cast<int>(12.0 / kDt); ++k) {
    const ContactResult r = model.evaluate(st, b.s, still_deck(), Surface{}, kDt);
    for (std::size_t i = 0; i < model.leg_count(); ++i) {
      max_ratio = std::max(max_ratio, r.legs[i].normal_force_N / model.leg(i).static_load_N);
    }
    b.step(r, kDt);
    max_up_mps = std::max(max_up_mps, -b.s.velocity_ned_mps.z());
  }
  EXPECT_LT(max_ratio, 1.3);
  EXPECT_LT(max_up_mps, 0.15);
  for (std::size_t i = 0; i < model.leg_count(); ++i) EXPECT_EQ(st.legs[i].penetration_offset_m, 0.0);
  // Back at the resting height of the main legs (nose and mains settle the
  // pitch; CG height within 2 cm of the mains' static point).
  EXPECT_NEAR(b.s.position_ned_m.z(), resting_cg_z(model, 1), 0.02);
  std::printf("initial penetration: peak load %.2f x static, max rise rate %.3f m/s\n", max_ratio, max_up_mps);
}

// NaN/Inf in any input: a status naming it, zero forces, state untouched.
TEST(ContactEdges, NonFiniteInputGivesStatus) {
  const ContactModel model(example_legs());
  RigidBody b = aw101_like_body();
  b.s.position_ned_m = Vec3(0.0, 0.0, resting_cg_z(model, 1));
  ContactState st;
  for (int k = 0; k < 10; ++k) b.step(model.evaluate(st, b.s, still_deck(), Surface{}, kDt), kDt);
  const ContactState before = st;
  const double nan = std::nan("");
  const auto check = [&](const common::BodyKinematics& body, const common::DeckState& deck, const Surface& s, double dt,
                         ContactStatus expected) {
    const ContactResult r = model.evaluate(st, body, deck, s, dt);
    EXPECT_EQ(r.status, expected) << to_string(r.status);
    EXPECT_EQ(r.force_body_N, Vec3::Zero());
    EXPECT_EQ(r.moment_body_Nm, Vec3::Zero());
    EXPECT_EQ(std::memcmp(&before, &st, sizeof(ContactState)), 0);
  };
  common::BodyKinematics body = b.s;
  body.position_ned_m.z() = nan;
  check(body, still_deck(), Surface{}, kDt, ContactStatus::kNonFiniteBody);
  body = b.s;
  body.q_world_body.w() = nan;
  check(body, still_deck(), Surface{}, kDt, ContactStatus::kNonFiniteBody);
  body = b.s;
  body.omega_body_radps.x() = std::numeric_limits<double>::infinity();
  check(body, still_deck(), Surface{}, kDt, ContactStatus::kNonFiniteBody);
  common::DeckState deck = still_deck();
  deck.spot_velocity_ned_mps.y() = nan;
  check(b.s, deck, Surface{}, kDt, ContactStatus::kNonFiniteDeck);
  deck = still_deck();
  deck.half_width_m = nan;
  check(b.s, deck, Surface{}, kDt, ContactStatus::kNonFiniteDeck);
  check(b.s, still_deck(), Surface{SurfaceKind::kSea, nan}, kDt, ContactStatus::kNonFiniteSurface);
  check(b.s, still_deck(), Surface{}, nan, ContactStatus::kBadStep);
  check(b.s, still_deck(), Surface{}, 0.0, ContactStatus::kBadStep);
  check(b.s, still_deck(), Surface{}, -kDt, ContactStatus::kBadStep);
  EXPECT_STREQ(to_string(ContactStatus::kNonFiniteDeck), "deck state not finite");
}

// The reaction on the ship is minus the deck legs' forces; its moment is
// about the landing spot. At rest the legs carry the weight.
TEST(ContactEdges, ShipReactionAndStaticLoads) {
  const ContactModel model(example_legs());
  RigidBody b = aw101_like_body();
  b.s.position_ned_m = Vec3(0.0, 0.0, resting_cg_z(model, 1));
  ContactState st;
  ContactResult r;
  for (int k = 0; k < static_cast<int>(6.0 / kDt); ++k) {
    r = model.evaluate(st, b.s, still_deck(), Surface{}, kDt);
    b.step(r, kDt);
  }
  Vec3 sum = Vec3::Zero(), moment = Vec3::Zero();
  for (std::size_t i = 0; i < model.leg_count(); ++i) {
    sum += r.legs[i].force_world_N;
    moment += b.s.point_position_ned(model.leg(i).position_body_m).cross(r.legs[i].force_world_N);
    // Static loads of the example file (moment balance about the CG): 1 %.
    EXPECT_NEAR(r.legs[i].normal_force_N / model.leg(i).static_load_N, 1.0, 0.01) << model.leg(i).name;
  }
  EXPECT_LT((r.ship_force_world_N + sum).norm(), 1e-6 * sum.norm());
  EXPECT_LT((r.ship_moment_world_Nm + moment).norm(), 1e-6 * (1.0 + moment.norm()));
  EXPECT_NEAR(-sum.z() / (b.mass_kg * kG), 1.0, 1e-3);
  EXPECT_EQ(r.legs_on_deck, 3u);
}

// evaluate() allocates nothing (operator new counted, Eigen's malloc guard on).
TEST(ContactEdges, EvaluateDoesNotAllocate) {
  const ContactModel model(example_legs(), ContactOptions{0.3e-3});
  RigidBody b = aw101_like_body();
  b.s.position_ned_m = Vec3(0.0, 0.0, resting_cg_z(model, 1) - 0.05);
  b.s.velocity_ned_mps = Vec3(0.3, 0.1, 1.0);
  const Surface sea{SurfaceKind::kSea, 8.0};
  ContactState st;
  LandingTracker tracker;
  std::uint64_t allocations = 0;
  {
    hsim::rt::alloc_counter::Scope scope;
    Eigen::internal::set_is_malloc_allowed(false);
    for (int k = 0; k < 2000; ++k) {
      const ContactResult r = model.evaluate(st, b.s, still_deck(), sea, kDt);
      tracker.update(k * kDt, r, b.s, still_deck());
      b.step(r, kDt);
    }
    Eigen::internal::set_is_malloc_allowed(true);
    allocations = scope.allocations();
  }
  EXPECT_EQ(allocations, 0u);
  EXPECT_TRUE(tracker.metrics().touched_down);
}

// Landing metrics from a touchdown at 1.5 m/s sink and 0.5 m/s forward,
// wheels 0.15 m above a still deck, CG 0.4 m behind and 0.2 m right of the
// spot. Expected (free fall, closed form): first contact at
// t = (-v + sqrt(v^2 + 2 g h)) / g, sink sqrt(v^2 + 2 g h), horizontal 0.5.
TEST(ContactEdges, LandingMetrics) {
  const ContactModel model(example_legs());
  RigidBody b = aw101_like_body();
  const double h = 0.15, v = 1.5;
  b.s.position_ned_m = Vec3(-0.4, 0.2, -2.0 - h);
  b.s.velocity_ned_mps = Vec3(0.5, 0.0, v);
  ContactState st;
  LandingTracker tracker;
  for (int k = 0; k < static_cast<int>(5.0 / kDt); ++k) {
    const ContactResult r = model.evaluate(st, b.s, still_deck(), Surface{}, kDt);
    tracker.update(k * kDt, r, b.s, still_deck());
    b.step(r, kDt);
  }
  const LandingMetrics& m = tracker.metrics();
  const double t_td = (-v + std::sqrt(v * v + 2.0 * kG * h)) / kG;
  const double sink = std::sqrt(v * v + 2.0 * kG * h);
  ASSERT_TRUE(m.touched_down);
  EXPECT_EQ(m.surface, SurfaceKind::kDeck);
  EXPECT_NEAR(m.touchdown_time_s, t_td, kDt);
  EXPECT_NEAR(m.x_from_spot_m, -0.4 + 0.5 * t_td, 0.01);
  EXPECT_NEAR(m.y_from_spot_m, 0.2, 1e-9);
  EXPECT_NEAR(m.roll_rel_deck_rad, 0.0, 1e-9);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_TRUE(m.legs[i].touched);
    EXPECT_NEAR(m.legs[i].sink_speed_mps, sink, 0.05) << i;
    EXPECT_NEAR(m.legs[i].horizontal_speed_mps, 0.5, 0.05) << i;
    EXPECT_GT(m.legs[i].peak_normal_load_N, model.leg(i).static_load_N);
  }
  EXPECT_TRUE(m.stayed_on_deck);
  EXPECT_FALSE(m.ditched);
}

}  // namespace
}  // namespace hsim::contact::test
