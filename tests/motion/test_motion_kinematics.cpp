// Head cue closed forms and Stewart kinematics round trips.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "common/units.hpp"
#include "motion/head_cue.hpp"
#include "motion/params.hpp"
#include "motion/stewart.hpp"

using namespace hsim::motion;
using hsim::units::deg_to_rad;
using hsim::units::kStandardGravity_mps2;

TEST(HeadCue, AtRestLevelReadsOneGUp) {
  // f = a - g with a = 0: (0, 0, -g0) in FRD. Exact.
  const HeadCue c = head_cue(HeadCueInput{}, Vec3(4.0, -0.5, -1.0));
  EXPECT_DOUBLE_EQ(c.specific_force_body_mps2.x(), 0.0);
  EXPECT_DOUBLE_EQ(c.specific_force_body_mps2.y(), 0.0);
  EXPECT_DOUBLE_EQ(c.specific_force_body_mps2.z(), -kStandardGravity_mps2);
}

TEST(HeadCue, PitchedAttitudeRotatesGravity) {
  // Nose up by theta at rest: f_body = (g sin theta, 0, -g cos theta). 1e-12.
  HeadCueInput in;
  const double th = deg_to_rad(10.0);
  in.body.q_world_body = hsim::frames::quat_from_euler({0.0, th, 0.0});
  const HeadCue c = head_cue(in, Vec3::Zero());
  EXPECT_NEAR(c.specific_force_body_mps2.x(), kStandardGravity_mps2 * std::sin(th), 1e-12);
  EXPECT_NEAR(c.specific_force_body_mps2.z(), -kStandardGravity_mps2 * std::cos(th), 1e-12);
}

TEST(HeadCue, CentripetalAndTangentialTerms) {
  // Yaw rate r about z, head at x = 4 m ahead of the CG: omega x (omega x r)
  // = (-r^2 * 4, 0, 0); alpha_z x r = (0, alpha_z * 4, 0). Exact closed form.
  HeadCueInput in;
  in.body.omega_body_radps = Vec3(0.0, 0.0, 0.5);
  in.alpha_body_radps2 = Vec3(0.0, 0.0, 0.25);
  in.accel_body_mps2 = Vec3(1.0, 0.0, 0.0);
  const HeadCue c = head_cue(in, Vec3(4.0, 0.0, 0.0));
  EXPECT_NEAR(c.specific_force_body_mps2.x(), 1.0 - 0.25 * 4.0, 1e-12);
  EXPECT_NEAR(c.specific_force_body_mps2.y(), 0.25 * 4.0, 1e-12);
  EXPECT_NEAR(c.specific_force_body_mps2.z(), -kStandardGravity_mps2, 1e-12);
  EXPECT_EQ(c.omega_body_radps, in.body.omega_body_radps);
}

TEST(Stewart, DefaultGeometryIsSymmetricAndMidStroke) {
  const MotionParams p = default_motion_params();
  EXPECT_FALSE(validate(p));
  const StewartKinematics k(p.geometry);
  const Lengths n = k.neutral_lengths();
  // Six equal legs at neutral (3-fold symmetry + mirror): 1e-12 m; neutral is mid-stroke by construction.
  for (double l : n) EXPECT_NEAR(l, n[0], 1e-12);
  EXPECT_NEAR(n[0], 0.5 * (p.geometry.min_length_m + p.geometry.max_length_m), 1e-12);
  // Pure heave up by dz: every leg changes by the same amount (symmetry).
  PlatformPose up;
  up.position_m.z() = -0.05;
  const Lengths lu = k.inverse(up);
  for (double l : lu) EXPECT_NEAR(l, lu[0], 1e-12);
  EXPECT_GT(lu[0], n[0]);
}

TEST(Stewart, InverseForwardRoundTripWithin1um) {
  // Acceptance: IK then FK recovers the pose within 1e-6 m (and rad), over
  // 2000 random poses inside +-0.08 m, +-12 deg.
  const MotionParams p = default_motion_params();
  const StewartKinematics k(p.geometry);
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> dpos(-0.08, 0.08), dang(-deg_to_rad(12.0), deg_to_rad(12.0));
  double worst_pos = 0.0, worst_ang = 0.0, worst_len = 0.0;
  int worst_it = 0;
  for (int n = 0; n < 2000; ++n) {
    PlatformPose pose;
    pose.position_m = Vec3(dpos(rng), dpos(rng), dpos(rng));
    pose.roll_rad = dang(rng);
    pose.pitch_rad = dang(rng);
    pose.yaw_rad = dang(rng);
    const Lengths l = k.inverse(pose);
    const auto fk = k.forward(l);  // from neutral
    ASSERT_TRUE(fk.converged) << n;
    worst_pos = std::max(worst_pos, (fk.pose.position_m - pose.position_m).norm());
    worst_ang = std::max({worst_ang, std::abs(fk.pose.roll_rad - pose.roll_rad),
                          std::abs(fk.pose.pitch_rad - pose.pitch_rad), std::abs(fk.pose.yaw_rad - pose.yaw_rad)});
    const Lengths l2 = k.inverse(fk.pose);
    for (std::size_t i = 0; i < 6; ++i) worst_len = std::max(worst_len, std::abs(l2[i] - l[i]));
    worst_it = std::max(worst_it, fk.iterations);
  }
  EXPECT_LT(worst_pos, 1e-6);
  EXPECT_LT(worst_ang, 1e-6);
  EXPECT_LT(worst_len, 1e-6);
  RecordProperty("worst_position_error_m", std::to_string(worst_pos));
  RecordProperty("worst_iterations", worst_it);
  std::printf("IK/FK round trip: worst position %.3g m, angle %.3g rad, length %.3g m, %d Newton iterations\n",
              worst_pos, worst_ang, worst_len, worst_it);
}
