// Actuator-space limits: the shaper never outputs a command outside the
// stroke, velocity or acceleration limits, whatever it is asked to do; the
// whole motion drive over random poses and random vehicle states.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "common/units.hpp"
#include "motion/actuator_shaper.hpp"
#include "motion/motion_system.hpp"

using namespace hsim::motion;
using hsim::units::deg_to_rad;

namespace {
constexpr double kDt = 0.0026;

struct LimitCheck {
  AxisLimits lim;
  double tol = 1e-9;  // relative: floating-point round-off only
  double x_prev = 0.0, v_prev = 0.0;
  bool started = false;
  double worst_v = 0.0, worst_a = 0.0;
  int violations = 0;
  void sample(double x, double dt) {
    if (x < lim.lo - 1e-12 || x > lim.hi + 1e-12) ++violations;
    if (started) {
      const double v = (x - x_prev) / dt;
      const double a = (v - v_prev) / dt;
      worst_v = std::max(worst_v, std::abs(v));
      worst_a = std::max(worst_a, std::abs(a));
      if (std::abs(v) > lim.v_max * (1.0 + tol) + 1e-12) ++violations;
      if (std::abs(a) > lim.a_max * (1.0 + tol) + 1e-9) ++violations;
      v_prev = v;
    }
    x_prev = x;
    started = true;
  }
};
}  // namespace

TEST(Shaper, TransparentInsideTheLimits) {
  // A slow sine from rest, well inside all limits (peak 0.1 m/s, 0.2 m/s^2),
  // is reproduced exactly (deadbeat with feed-forward): error 1e-12 m.
  AxisLimits lim{0.0, 1.0, 0.5, 5.0};
  ActuatorShaper1 s;
  s.reset(0.5);
  double worst = 0.0;
  bool limited = false;
  for (int k = 0; k < 5000; ++k) {
    const double t = 0.55 - 0.05 * std::cos(2.0 * k * kDt);
    s.step(t, lim, kDt);
    worst = std::max(worst, std::abs(s.position() - t));
    limited = limited || s.limited();
  }
  EXPECT_LT(worst, 1e-12);
  EXPECT_FALSE(limited);
}

TEST(Shaper, StepReachesTargetTimeOptimallyWithoutOvershoot) {
  // Rest-to-rest move of 0.2 m with v_max 0.3 m/s, a_max 4 m/s^2: the
  // continuous time-optimal time is d/v + v/a = 0.741 s; discrete within 3 steps.
  AxisLimits lim{0.0, 1.0, 0.3, 4.0};
  ActuatorShaper1 s;
  s.reset(0.2);
  LimitCheck chk{lim};
  chk.sample(0.2, kDt);
  int k = 0;
  double overshoot = 0.0;
  for (; k < 2000; ++k) {
    s.step(0.4, lim, kDt);
    chk.sample(s.position(), kDt);
    overshoot = std::max(overshoot, s.position() - 0.4);
    if (std::abs(s.position() - 0.4) < 1e-9 && std::abs(s.velocity()) < 1e-9) break;
  }
  EXPECT_EQ(chk.violations, 0);
  EXPECT_LT(overshoot, 1e-9);
  EXPECT_NEAR(k * kDt, 0.2 / 0.3 + 0.3 / 4.0, 3 * kDt);
}

TEST(Shaper, FuzzRandomTargetsNeverLeaveTheLimits) {
  // Random jumps, ramps, noise and NaN targets, including targets far outside
  // the stroke. Expected: zero violations of position, v and a.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  AxisLimits lim{0.575, 0.825, 0.3, 4.0};
  ActuatorShaper1 s;
  s.reset(0.6);
  LimitCheck chk{lim};
  chk.sample(0.6, kDt);
  double target = 0.7;
  for (int k = 0; k < 400000; ++k) {
    const double r = u(rng);
    if (r < 0.002)
      target = -1.0 + 3.0 * u(rng);  // jump anywhere, even far outside
    else if (r < 0.004)
      target = std::nan("");
    else if (r < 0.5)
      target += 0.002 * (u(rng) - 0.5);  // noise
    if (!std::isfinite(target) && u(rng) < 0.01) target = 0.7;
    s.step(target, lim, kDt);
    chk.sample(s.position(), kDt);
  }
  EXPECT_EQ(chk.violations, 0);
  EXPECT_LE(chk.worst_v, lim.v_max * (1 + 1e-9));
  EXPECT_LE(chk.worst_a, lim.a_max * (1 + 1e-9));
  std::printf("shaper fuzz: worst |v| %.6f (limit %.3f) m/s, worst |a| %.6f (limit %.3f) m/s^2\n", chk.worst_v,
              lim.v_max, chk.worst_a, lim.a_max);
}

TEST(MotionDrive, FuzzRandomVehicleStatesNeverCommandOutsideLimits) {
  // The whole drive (head cue, washout, IK, safety, shaper) with random
  // vehicle states: random-walk accelerations up to +-3 g, rates up to
  // +-2 rad/s, angular accelerations, sudden jumps, random attitudes, random
  // pause / engage / stale input. Checked on the output sequence itself.
  MotionParams p = default_motion_params();
  MotionSystem m(p);
  const AxisLimits lim = m.axis_limits();
  std::array<LimitCheck, 6> chk;
  for (std::size_t i = 0; i < 6; ++i) {
    chk[i].lim = lim;
    chk[i].sample(m.park_lengths()[i], kDt);
  }
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  MotionInput in;
  in.command.power = true;
  in.command.engage = true;
  Vec3 acc = Vec3::Zero(), w = Vec3::Zero();
  int engaged_steps = 0, limited_steps = 0;
  for (int k = 0; k < 300000; ++k) {
    const double r = 0.5 * (u(rng) + 1.0);
    if (r < 0.001) acc = Vec3(u(rng), u(rng), u(rng)) * 3.0 * 9.81;  // jump
    acc += Vec3(u(rng), u(rng), u(rng)) * 0.3;
    acc = acc.cwiseMax(-30.0).cwiseMin(30.0);
    w += Vec3(u(rng), u(rng), u(rng)) * 0.02;
    w = w.cwiseMax(-2.0).cwiseMin(2.0);
    in.vehicle.accel_body_mps2 = acc;
    in.vehicle.body.omega_body_radps = w;
    in.vehicle.alpha_body_radps2 = Vec3(u(rng), u(rng), u(rng)) * 5.0;
    in.vehicle.body.q_world_body = hsim::frames::quat_from_euler({u(rng) * 0.5, u(rng) * 0.5, u(rng) * 3.0});
    in.fresh_state = r > 0.0005 || (k % 1000) > 100;  // occasional stale bursts
    in.command.pause = (k % 50000) > 45000;
    in.command.engage = (k % 50000) < 40000;
    const MotionOutput& o = m.step(in, kDt);
    for (std::size_t i = 0; i < 6; ++i) chk[i].sample(o.length_m[i], kDt);
    engaged_steps += o.state == SafetyState::kEngaged;
    limited_steps += o.shaper_limited;
  }
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_EQ(chk[i].violations, 0) << "actuator " << i + 1;
    EXPECT_LE(chk[i].worst_v, lim.v_max * (1 + 1e-9));
    EXPECT_LE(chk[i].worst_a, lim.a_max * (1 + 1e-9));
  }
  EXPECT_GT(engaged_steps, 100000);  // the fuzz did exercise the engaged drive
  EXPECT_GT(limited_steps, 0);       // and the limits did bind
  std::printf("drive fuzz: engaged %d steps, shaper limiting %d steps, worst |v| %.4f m/s, worst |a| %.4f m/s^2\n",
              engaged_steps, limited_steps, chk[0].worst_v, chk[0].worst_a);
}

TEST(MotionDrive, RandomPosesThroughIkAndShaperStayInsideLimits) {
  // Random poses (many outside the workspace) straight into IK + shaper.
  const MotionParams p = default_motion_params();
  const StewartKinematics k(p.geometry);
  MotionSystem m(p);
  const AxisLimits lim = m.axis_limits();
  ActuatorShaper<6> s;
  s.reset(m.neutral_lengths());
  std::array<LimitCheck, 6> chk;
  for (std::size_t i = 0; i < 6; ++i) {
    chk[i].lim = lim;
    chk[i].sample(m.neutral_lengths()[i], kDt);
  }
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  PlatformPose pose;
  for (int n = 0; n < 200000; ++n) {
    if (n % 200 == 0) {
      pose.position_m = Vec3(u(rng), u(rng), u(rng)) * 0.3;
      pose.roll_rad = u(rng) * deg_to_rad(30.0);
      pose.pitch_rad = u(rng) * deg_to_rad(30.0);
      pose.yaw_rad = u(rng) * deg_to_rad(30.0);
    }
    const Lengths& l = s.step(k.inverse(pose), lim, kDt);
    for (std::size_t i = 0; i < 6; ++i) chk[i].sample(l[i], kDt);
  }
  for (std::size_t i = 0; i < 6; ++i) EXPECT_EQ(chk[i].violations, 0) << "actuator " << i + 1;
}
