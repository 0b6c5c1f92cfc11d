// Force feel: the measured force/position curve equals the configured one
// within 2 %, trim release moves the spring centre, beep trim moves it at the
// configured rate, AFCS parallel trim back-drives the stick; no allocation.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>

#include "loading/force_feel.hpp"
#include "rt/alloc_counter.hpp"

using namespace hsim::loading;

namespace {
constexpr double kDt = 0.0026;

AxisParams cyclic_with_detent() {
  AxisParams p = default_loading_params().axes[0];
  p.detent_count = 1;
  p.detents[0] = {0.06, 3.0, 0.01};
  return p;
}

// Quasi-static sweep: the pilot force ramps slowly; the position is sampled
// with the applied force. Returns the worst deviation of the measured
// force from F_static(x) + friction * direction, relative to the configured
// force (floor 1 N near the trim point, where the curve crosses zero).
double sweep_worst_error(const AxisParams& p, double f_from, double f_to, double seconds, double friction_sign,
                         int& snapped) {
  ForceFeelAxis a(p);
  a.reset(0.0, 0.0);
  AxisInput in;
  const int n = static_cast<int>(seconds / kDt);
  double worst = 0.0;
  for (int k = 0; k <= n; ++k) {
    in.pilot_force_N = f_from + (f_to - f_from) * k / n;
    const AxisOutput& o = a.step(in, kDt);
    if (o.stuck || o.at_stop) continue;  // no motion: the force is anywhere in the friction band
    // Where the curve's slope is negative (the far side of a detent) no
    // equilibrium is stable: a force-driven stick snaps across. Those samples
    // are not on the quasi-static curve (sweep speed ~1.5 mm/s, snap > 5 mm/s).
    if (std::abs(o.velocity_mps) > 0.005) {
      ++snapped;
      continue;
    }
    const double configured = a.static_force_N(o.position_m) + friction_sign * p.friction_N;
    // Damping adds c v (quasi-static: v ~ 1e-3 m/s -> 0.015 N); kept in the error.
    worst = std::max(worst, std::abs(in.pilot_force_N - configured) / std::max(1.0, std::abs(configured)));
  }
  return worst;
}
}  // namespace

TEST(ForceFeel, StaticCurveIsContinuousAndHasTheConfiguredGradient) {
  const AxisParams p = cyclic_with_detent();
  ForceFeelAxis a(p);
  a.reset(0.0, 0.0);
  // Gradient beyond breakout: (F(0.03) - F(0.02)) / 0.01 = 263 N/m exactly (linear region).
  EXPECT_NEAR((a.static_force_N(0.03) - a.static_force_N(0.02)) / 0.01, p.gradient_N_per_m, 1e-9);
  // Breakout: F(w_b) = K w_b + B_o.
  EXPECT_NEAR(a.static_force_N(p.breakout_width_m), p.gradient_N_per_m * p.breakout_width_m + p.breakout_N, 1e-12);
  // No discontinuity anywhere (MIL figure: "no undesirable discontinuities"):
  // |dF| over 10 um below 10 um * the stiffest local gradient.
  double worst_jump = 0.0;
  for (double x = p.min_m; x < p.max_m; x += 1e-5)
    worst_jump = std::max(worst_jump, std::abs(a.static_force_N(x + 1e-5) - a.static_force_N(x)));
  EXPECT_LT(worst_jump,
            1e-5 * (p.soft_stop_gradient_N_per_m + p.breakout_N / p.breakout_width_m + p.gradient_N_per_m + 1e3));
  // Default cyclic meets the quoted MIL figures: first-inch gradient in
  // [0.5, 2.0] lb/in and first-inch force >= breakout + friction.
  const double lb = 4.4482216152605, inch = 0.0254;
  const double first_inch = a.static_force_N(inch);
  EXPECT_GE(first_inch, p.breakout_N + p.friction_N);
  EXPECT_GE(p.gradient_N_per_m / (lb / inch), 0.5);
  EXPECT_LE(p.gradient_N_per_m / (lb / inch), 2.0);
}

TEST(ForceFeel, MeasuredForcePositionCurveEqualsConfiguredWithin2Percent) {
  // Acceptance: 2 %. Quasi-static force sweeps out to +-45 N (through the
  // breakout, the spring and into the soft stop) with friction: the measured
  // force equals F_static(x) + friction x direction. Detents are left out of
  // this sweep: beyond a detent's peak the slope is negative, no equilibrium
  // is stable and a force-driven stick snaps across (checked separately).
  AxisParams p = default_loading_params().axes[0];
  int snapped_up = 0, snapped_down = 0;
  const double up = sweep_worst_error(p, 0.0, 45.0, 120.0, +1.0, snapped_up);
  const double down = sweep_worst_error(p, 0.0, -45.0, 120.0, -1.0, snapped_down);
  EXPECT_LT(up, 0.02);
  EXPECT_LT(down, 0.02);
  EXPECT_EQ(snapped_up + snapped_down, 0);  // every moving sample was quasi-static
  std::printf("force/position curve: worst deviation %.3f %% (push +), %.3f %% (push -)\n", 100 * up, 100 * down);
}

TEST(ForceFeel, DetentHoldsTheStick) {
  // The detent (0.06 m, 3 N, half-width 10 mm) adds its peak force at +-w/2
  // and nothing outside its width (closed form, 1e-12 N); a hands-off stick
  // released inside it, with the spring centred there, settles at its centre
  // within the friction band (F_c / (K + pi F_d / w) = 2.2 / 1205 m).
  AxisParams p = cyclic_with_detent();
  ForceFeelAxis a(p);
  AxisParams plain = p;
  plain.detent_count = 0;
  ForceFeelAxis b(plain);
  EXPECT_NEAR(a.static_force_N(0.065, 0.0) - b.static_force_N(0.065, 0.0), 3.0, 1e-12);
  EXPECT_NEAR(a.static_force_N(0.055, 0.0) - b.static_force_N(0.055, 0.0), -3.0, 1e-12);
  EXPECT_NEAR(a.static_force_N(0.071, 0.0) - b.static_force_N(0.071, 0.0), 0.0, 1e-12);
  a.reset(0.064, 0.06);
  AxisInput in;
  for (int k = 0; k < 3000; ++k) a.step(in, kDt);
  EXPECT_NEAR(a.output().position_m, 0.06, p.friction_N / (p.gradient_N_per_m + 3.141592653589793 * 3.0 / 0.01) + 1e-4);
}

TEST(ForceFeel, StuckWithinFrictionAndBreakout) {
  // A force below breakout + friction does not move the stick from trim.
  AxisParams p = default_loading_params().axes[0];
  ForceFeelAxis a(p);
  a.reset(0.0, 0.0);
  AxisInput in;
  in.pilot_force_N = 0.9 * p.friction_N;
  for (int k = 0; k < 1000; ++k) a.step(in, kDt);
  EXPECT_EQ(a.output().position_m, 0.0);
  EXPECT_TRUE(a.output().stuck);
}

TEST(ForceFeel, TrimReleaseMovesTheSpringCentre) {
  AxisParams p = default_loading_params().axes[0];
  ForceFeelAxis a(p);
  a.reset(0.0, 0.0);
  AxisInput in;
  in.trim_release = true;
  in.pilot_force_N = 3.0;  // free stick: moves against friction + damping only
  for (int k = 0; k < 200; ++k) a.step(in, kDt);
  const double x_released = a.output().position_m;
  ASSERT_GT(x_released, 0.02);
  ASSERT_LT(x_released, 0.06);
  in.trim_release = false;
  in.pilot_force_N = 0.0;
  for (int k = 0; k < 2000; ++k) a.step(in, kDt);
  // The new spring centre is where the stick was released; the stick stays there (1 mm:
  // the breakout band around the trim point is 1 mm wide).
  EXPECT_NEAR(a.trim_m(), x_released, 1e-3);
  EXPECT_NEAR(a.output().position_m, a.trim_m(), 1e-3);
  EXPECT_NEAR(a.static_force_N(a.trim_m() + 0.02) - a.static_force_N(a.trim_m()),
              p.gradient_N_per_m * 0.02 + p.breakout_N, 1e-9);
}

TEST(ForceFeel, BeepTrimMovesTheCentreAtTheConfiguredRate) {
  AxisParams p = default_loading_params().axes[0];
  ForceFeelAxis a(p);
  a.reset(0.0, 0.0);
  AxisInput in;
  in.beep = +1;
  const double t = 3.0;
  for (int k = 0; k < static_cast<int>(t / kDt); ++k) a.step(in, kDt);
  const double rate = a.trim_m() / (static_cast<int>(t / kDt) * kDt);
  // Configured 0.01 m/s; tolerance 0.1 % (FAA 14 CFR Part 60 allows 10 % on a simulator's trim rate).
  EXPECT_NEAR(rate, p.trim_rate_mps, 1e-3 * p.trim_rate_mps);
  // Back-driven stick: hands off, the stick follows the spring centre.
  in.beep = 0;
  for (int k = 0; k < 2000; ++k) a.step(in, kDt);
  EXPECT_NEAR(a.output().position_m, a.trim_m(), 1e-3);
  std::printf("beep trim: measured %.6f m/s (configured %.6f)\n", rate, p.trim_rate_mps);
}

TEST(ForceFeel, AfcsParallelTrimBackDrivesTheStick) {
  AxisParams p = default_loading_params().axes[0];
  ForceFeelAxis a(p);
  a.reset(0.0, 0.0);
  AxisInput in;
  in.afcs_trim_position_valid = true;
  in.afcs_trim_position_m = 0.04;
  for (int k = 0; k < 2000; ++k) a.step(in, kDt);
  EXPECT_NEAR(a.trim_m(), 0.04, 1e-12);
  EXPECT_NEAR(a.output().position_m, 0.04, 1e-3);
  // The AFCS rate is limited to afcs_trim_limit_mps.
  in.afcs_trim_position_m = -0.04;
  a.step(in, 0.1);
  EXPECT_NEAR(a.trim_m(), 0.04 - p.afcs_trim_limit_mps * 0.1, 1e-12);
}

TEST(ForceFeel, NeverBeyondTheHardStopsAndNoAllocation) {
  const LoadingParams params = default_loading_params();
  ForceFeel feel(params);
  std::array<AxisInput, kAxisCount> in{};
  for (auto& i : in) i.pilot_force_N = 500.0;  // far beyond any stop
  for (int k = 0; k < 500; ++k) feel.step(in, kDt);
  std::uint64_t n = 0;
  {
    hsim::rt::alloc_counter::Scope scope;
    Eigen::internal::set_is_malloc_allowed(false);
    for (int k = 0; k < 10000; ++k) {
      for (auto& i : in) i.pilot_force_N = 500.0 * std::sin(k * 0.01);
      const auto& o = feel.step(in, kDt);
      for (std::size_t ax = 0; ax < kAxisCount; ++ax) {
        const auto& pa = params.axes[ax];
        ASSERT_GE(o[ax].position_m, pa.min_m);
        ASSERT_LE(o[ax].position_m, pa.max_m);
      }
    }
    Eigen::internal::set_is_malloc_allowed(true);
    n = scope.allocations();
  }
  EXPECT_EQ(n, 0u);
}
