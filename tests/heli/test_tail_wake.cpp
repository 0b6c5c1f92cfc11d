// The main rotor's wake on the horizontal stabilizer (Surface::
// main_rotor_wake_factor): the geometry of the skewed wake and the
// vortex-cylinder downwash, against their closed forms.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "heli/trim.hpp"
#include "heli_test_support.hpp"

namespace hsim::heli {
namespace {

struct AtTrim {
  TrimResult trim;
  Outputs out;
};

AtTrim trimmed(const Params& p, double speed_kt) {
  const Model m(p);
  TrimTarget t;
  t.speed_kt = speed_kt;
  AtTrim a;
  a.trim = trim(m, t);
  EXPECT_TRUE(a.trim.converged) << speed_kt << " kt: " << a.trim.message;
  Inputs in;
  in.controls = a.trim.controls;
  m.evaluate(a.trim.state, in, a.out);
  return a;
}

TEST(TailWake, InHoverADiscCentreTailSeesTheVortexCylindersDownwash) {
  // A stabilizer half a radius aft of the hub and 2 m below it: in hover the
  // wake goes straight down, so the tail is well inside it, 2 m downstream
  // of the disc, where a semi-infinite vortex cylinder induces
  // v_i (1 + s / sqrt(s^2 + R^2)) along its axis.
  Params p = test::aw101();
  const double R = p.main_rotor.radius_m;
  p.horizontal_stabilizer.position_body_m = p.main_rotor.hub_position_body_m + Vec3(-0.5 * R, 0.0, 2.0);
  p.horizontal_stabilizer.main_rotor_wake_factor = 1.0;
  const AtTrim a = trimmed(p, 0.0);
  const double v_i = a.out.inflow_ratio * a.out.rotor_speed_radps * R;
  // In a hover trim the tip-path plane is level (its thrust holds the
  // weight): s is the tail's depth below the hub in the world (the body
  // pitches nose up 3.8 deg, so more than the 2 m in body axes).
  const Vec3 d_world =
      a.trim.state.body.q_world_body * (p.horizontal_stabilizer.position_body_m - p.main_rotor.hub_position_body_m);
  const double s = d_world.z();
  EXPECT_GT(s, 2.1);
  EXPECT_DOUBLE_EQ(a.out.stabilizer_in_wake, 1.0);
  EXPECT_NEAR(a.out.stabilizer_downwash_mps, v_i * (1.0 + s / std::sqrt(s * s + R * R)), 0.005 * v_i);
  // Half the factor, half the downwash.
  p.horizontal_stabilizer.main_rotor_wake_factor = 0.5;
  const Model m(p);
  Inputs in;
  in.controls = a.trim.controls;
  Outputs half;
  m.evaluate(a.trim.state, in, half);
  EXPECT_NEAR(half.stabilizer_downwash_mps, 0.5 * a.out.stabilizer_downwash_mps, 1e-9);
}

TEST(TailWake, TheAw101TailIsOutOfTheWakeInHoverAndInItInTransitionWhereItPitchesTheNoseUp) {
  // The AW101's tailplane is 10.75 m aft of the hub, beyond the 9.3 m
  // radius: in hover the wake misses it. As the wake skews aft (wake skew
  // angle atan(mu / lambda) past about 45 deg: 1.4 m below the hub, 1.45 m
  // beyond the disc's edge) it sweeps over the tail: the download on the
  // tail pitches the nose up and the trim needs more forward cyclic.
  Params p = test::aw101();
  p.horizontal_stabilizer.main_rotor_wake_factor = 1.0;
  Params none = p;
  none.horizontal_stabilizer.main_rotor_wake_factor = 0.0;
  const AtTrim hover = trimmed(p, 0.0), slow = trimmed(p, 10.0), transition = trimmed(p, 30.0);
  EXPECT_EQ(hover.out.stabilizer_in_wake, 0.0);
  EXPECT_EQ(hover.out.stabilizer_downwash_mps, 0.0);
  EXPECT_EQ(slow.out.stabilizer_in_wake, 0.0);
  EXPECT_DOUBLE_EQ(transition.out.stabilizer_in_wake, 1.0);
  EXPECT_GT(transition.out.stabilizer_downwash_mps, 5.0) << "m/s";
  const AtTrim clean = trimmed(none, 30.0);
  const double more_forward_deg = (clean.trim.controls.theta1s_rad - transition.trim.controls.theta1s_rad) * 57.29578;
  EXPECT_GT(more_forward_deg, 0.3) << "forward cyclic against the tail's download (theta1s lower)";
  EXPECT_GT(transition.trim.pitch_rad, clean.trim.pitch_rad) << "the nose up";
  // Without the factor nothing changes in hover (the wake misses the tail either way).
  EXPECT_EQ(trimmed(none, 0.0).trim.controls.theta1s_rad, hover.trim.controls.theta1s_rad);
}

TEST(TailWake, TheAw101FilesTailplaneIsSetForTheCruiseInTheWakeAndPitchesTheNoseUpInTransition) {
  // The AW101 file flies the whole wake (factor 1) with its tailplane at
  // +4 deg, set so that at 120 kt, in the wake's downwash, the tailplane
  // flies at the angle of attack the earlier -2 deg tailplane had there
  // without the wake, and so the cruise trim is that earlier one. Below
  // the cruise, the wake's download on the tail pitches the nose up.
  const double deg = 180.0 / std::numbers::pi;
  const Params p = test::aw101();
  ASSERT_EQ(p.horizontal_stabilizer.main_rotor_wake_factor, 1.0);
  ASSERT_NEAR(p.horizontal_stabilizer.incidence_rad * deg, 4.0, 1e-9);
  Params earlier = p;
  earlier.horizontal_stabilizer.main_rotor_wake_factor = 0.0;
  earlier.horizontal_stabilizer.incidence_rad = -2.0 / deg;
  const AtTrim cruise = trimmed(p, 120.0), cruise_before = trimmed(earlier, 120.0);
  EXPECT_GT(cruise.out.stabilizer_in_wake, 0.99);
  EXPECT_GT(cruise.out.stabilizer_downwash_mps, 5.0) << "m/s";
  EXPECT_EQ(cruise_before.out.stabilizer_downwash_mps, 0.0);
  EXPECT_NEAR(cruise.trim.averaged.stabilizer_angle_of_attack_rad * deg,
              cruise_before.trim.averaged.stabilizer_angle_of_attack_rad * deg, 0.1);
  EXPECT_NEAR(cruise.trim.pitch_rad * deg, cruise_before.trim.pitch_rad * deg, 0.1);
  EXPECT_NEAR(cruise.trim.controls.theta1s_rad * deg, cruise_before.trim.controls.theta1s_rad * deg, 0.1);
  const AtTrim transition = trimmed(p, 60.0), transition_before = trimmed(earlier, 60.0);
  EXPECT_GT((transition.trim.pitch_rad - transition_before.trim.pitch_rad) * deg, 1.0) << "the nose up";
  EXPECT_GT((transition_before.trim.controls.theta1s_rad - transition.trim.controls.theta1s_rad) * deg, 0.8)
      << "more forward cyclic";
  // In hover the wake misses the tail: the two files hover alike.
  const AtTrim hover = trimmed(p, 0.0), hover_before = trimmed(earlier, 0.0);
  EXPECT_EQ(hover.out.stabilizer_in_wake, 0.0);
  EXPECT_NEAR(hover.trim.pitch_rad * deg, hover_before.trim.pitch_rad * deg, 0.01);
}

TEST(TailWake, AFactorOutsideZeroToTwoIsRefused) {
  Params p = test::aw101();
  p.horizontal_stabilizer.main_rotor_wake_factor = 2.5;
  const auto e = validate(p);
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->key, "horizontal_stabilizer.main_rotor_wake_factor");
}

}  // namespace
}  // namespace hsim::heli
