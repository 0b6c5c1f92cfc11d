// Classical washout: the 0.2 g longitudinal step and stepped-sine frequency
// responses of every channel against the configured transfer functions.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>

#include "common/units.hpp"
#include "motion/washout.hpp"

using namespace hsim::motion;
using hsim::units::deg_to_rad;
using hsim::units::rad_to_deg;

namespace {
constexpr double kDt = 0.0026;  // the dynamics tick (seed paper eq. 1, 110 steps/rev at 21.98 rad/s)
constexpr double kG = 9.80665;

HeadCue level(double fx, double fy, double dfz, const Vec3& w = Vec3::Zero()) {
  HeadCue c;
  c.specific_force_body_mps2 = Vec3(fx, fy, -kG + dfz);
  c.omega_body_radps = w;
  return c;
}
}  // namespace

TEST(Washout, SustainedLongitudinalStepOnsetTiltAndReturn) {
  const WashoutParams p = default_motion_params().washout;
  ClassicalWashout w(p);
  const double a = 0.2 * kG;
  const double t_on = 1.0, t_off = 61.0, t_end = 141.0;
  double peak_cue = 0.0, peak_sf_1s = 0.0, max_tilt_rate = 0.0, max_pitch_rate = 0.0, max_x = 0.0;
  double prev_pitch = 0.0, x_at_off = 0.0, pitch_at_off = 0.0;
  const auto n = static_cast<int>(t_end / kDt);
  for (int k = 0; k < n; ++k) {
    const double t = k * kDt;
    const bool on = t >= t_on && t < t_off;
    const WashoutOutput& o = w.step(level(on ? a : 0.0, 0.0, 0.0), kDt);
    if (t >= t_on && t < t_on + 1.0) {
      peak_cue = std::max(peak_cue, o.accel_cue_mps2.x());
      peak_sf_1s = std::max(peak_sf_1s, o.platform_specific_force_mps2.x());
    }
    max_tilt_rate = std::max(max_tilt_rate, std::abs(o.tilt_pitch_rate_radps));
    max_pitch_rate = std::max(max_pitch_rate, std::abs(o.pose.pitch_rad - prev_pitch) / kDt);
    prev_pitch = o.pose.pitch_rad;
    max_x = std::max(max_x, std::abs(o.pose.position_m.x()));
    if (k + 1 < n && (k + 1) * kDt >= t_off && t < t_off) {
      x_at_off = o.pose.position_m.x();
      pitch_at_off = o.pose.pitch_rad;
    }
  }
  const WashoutOutput& end = w.output();
  const double scale = p.translation[0].scale;
  // Onset: the high-pass passes the step's leading edge: initial value of
  // s^2/(s^2+..) * s/(s+wb) applied to a step = the step (scaled): >= 90 %.
  EXPECT_GT(peak_cue, 0.9 * scale * a);
  EXPECT_GT(peak_sf_1s, 0.9 * scale * a);  // felt forward specific force at onset
  // Tilt rate never above the limit (3 deg/s), in the tilt channel and in the pose.
  EXPECT_LE(max_tilt_rate, p.tilt.max_rate_radps * (1.0 + 1e-9));
  EXPECT_LE(max_pitch_rate, p.tilt.max_rate_radps * (1.0 + 1e-6));
  // Sustained cue by tilt: the tilt channel settles at max * tanh(asin(0.2)
  // / max) (its soft limit), and the pose's soft limit applies on top. 0.01 deg.
  const double tilt_expected = p.tilt.max_tilt_rad * std::tanh(std::asin(0.2 * p.tilt.scale) / p.tilt.max_tilt_rad);
  const double pitch_expected = p.pose_limit[4] * std::tanh(tilt_expected / p.pose_limit[4]);
  EXPECT_NEAR(rad_to_deg(pitch_at_off), rad_to_deg(pitch_expected), 0.01);
  // The translation washes out while the step is held: the order-3 filter's
  // slowest pole is omega_b = 0.125 rad/s (time constant 8 s); 60 s after
  // the onset the linear response is 0.5 A/omega_n^2 e^{-7.5} < 0.4 mm.
  EXPECT_LT(std::abs(x_at_off), 1e-3);
  EXPECT_LE(max_x, p.pose_limit[0]);  // soft limit: never beyond the envelope
  // Back to neutral 80 s after the step ends: x within 1 mm, tilt 0.01 deg.
  EXPECT_LT(std::abs(end.pose.position_m.x()), 1e-3);
  EXPECT_NEAR(rad_to_deg(end.pose.pitch_rad), 0.0, 0.01);
  std::printf(
      "0.2 g step: onset cue %.3f m/s^2 (scaled step %.3f), max tilt rate %.4f deg/s, tilt %.3f deg, "
      "max |x| %.4f m, x at release %.5f m, x at end %.5f m\n",
      peak_cue, scale * a, rad_to_deg(max_tilt_rate), rad_to_deg(pitch_at_off), max_x, x_at_off,
      end.pose.position_m.x());
}

namespace {
// Measures the steady-state response of `channel` (input -> output) at f_hz
// by correlating over whole periods after the transients have decayed.
template <typename F>
std::complex<double> measure(F&& step, double f_hz, double amplitude, double settle_s) {
  const double w = 2.0 * std::numbers::pi * f_hz;
  const int per_period = static_cast<int>(std::lround(1.0 / (f_hz * kDt)));
  const double dt = 1.0 / (f_hz * per_period);  // integer samples per period
  const int settle = static_cast<int>(settle_s / dt / per_period + 1) * per_period;
  const int periods = std::max(2, static_cast<int>(std::ceil(20.0 * f_hz)));
  std::complex<double> acc(0.0, 0.0);
  for (int k = 0; k < settle + periods * per_period; ++k) {
    const double t = k * dt;
    const double y = step(amplitude * std::sin(w * t), dt);
    if (k >= settle) acc += y * std::complex<double>(std::sin(w * t), std::cos(w * t));
  }
  // y = |H| A sin(wt + phi) -> sum y e^{...} = N/2 |H| A e^{i phi} with the basis sin + i cos.
  const double n = periods * per_period;
  return acc * (2.0 / (n * amplitude));
}

WashoutParams linear_params() {
  WashoutParams p = default_motion_params().washout;
  for (auto& t : p.translation) t.limit_mps2 = kNoLimit;
  for (auto& r : p.rotation) r.limit_radps = kNoLimit;
  p.pose_limit.fill(kNoLimit);
  p.tilt.max_tilt_rad = 10.0;
  return p;
}

void expect_match(std::complex<double> measured, std::complex<double> expected, const char* what, double f) {
  // Tustin at 2.6 ms: frequency warping (w T)^2 / 12 < 0.06 % up to 5 Hz;
  // tolerance 1 % in magnitude and 0.5 deg in phase.
  const double mag_err = std::abs(std::abs(measured) / std::abs(expected) - 1.0);
  const double ph_err = std::abs(rad_to_deg(std::arg(measured / expected)));
  EXPECT_LT(mag_err, 0.01) << what << " at " << f << " Hz";
  EXPECT_LT(ph_err, 0.5) << what << " at " << f << " Hz";
  std::printf("%-14s %6.3f Hz  |H| %.5g (expected %.5g)  phase %8.3f deg (expected %8.3f)\n", what, f,
              std::abs(measured), std::abs(expected), rad_to_deg(std::arg(measured)), rad_to_deg(std::arg(expected)));
}
}  // namespace

TEST(Washout, TranslationalChannelsMatchConfiguredFilters) {
  const WashoutParams p = linear_params();
  for (int axis = 0; axis < 3; ++axis) {
    for (double f : {0.02, 0.05, 0.2, 0.5, 1.0, 2.0, 5.0}) {
      ClassicalWashout w(p);
      const auto y = measure(
          [&](double u, double dt) {
            Vec3 df = Vec3::Zero();
            df[axis] = u;
            return w.step(level(df.x(), df.y(), df.z()), dt).pose.position_m[axis];
          },
          f, 0.5, 80.0);
      expect_match(y, w.translation_position_response(axis, 2.0 * std::numbers::pi * f),
                   axis == 0   ? "surge x/f_x"
                   : axis == 1 ? "sway y/f_y"
                               : "heave z/f_z",
                   f);
    }
  }
}

TEST(Washout, RotationalChannelsMatchConfiguredFilters) {
  const WashoutParams p = linear_params();
  for (int axis = 0; axis < 3; ++axis) {
    for (double f : {0.05, 0.2, 0.5, 1.0, 2.0, 5.0}) {
      ClassicalWashout w(p);
      const auto y = measure(
          [&](double u, double dt) {
            Vec3 rate = Vec3::Zero();
            rate[axis] = u;
            const PlatformPose& pose = w.step(level(0.0, 0.0, 0.0, rate), dt).pose;
            return axis == 0 ? pose.roll_rad : axis == 1 ? pose.pitch_rad : pose.yaw_rad;
          },
          f, 0.01, 20.0);
      expect_match(y, w.rotation_angle_response(axis, 2.0 * std::numbers::pi * f),
                   axis == 0   ? "roll/p"
                   : axis == 1 ? "pitch/q"
                               : "yaw/r",
                   f);
    }
  }
}

TEST(Washout, TiltChannelsMatchConfiguredLowPass) {
  // Small amplitude so that the 3 deg/s rate limit does not bind (asin and
  // tanh are linear to 1e-5 there). Rotational input is zero, so the pose
  // angle is the tilt. Pitch follows +f_x / g, roll follows -f_y / g.
  WashoutParams p = linear_params();
  for (int axis = 0; axis < 2; ++axis) {
    for (double f : {0.02, 0.05, 0.1, 0.2, 0.5}) {
      ClassicalWashout w(p);
      double max_rate = 0.0;
      const auto y = measure(
          [&](double u, double dt) {
            const WashoutOutput& o = w.step(axis == 0 ? level(u, 0.0, 0.0) : level(0.0, u, 0.0), dt);
            max_rate = std::max({max_rate, std::abs(o.tilt_pitch_rate_radps), std::abs(o.tilt_roll_rate_radps)});
            return axis == 0 ? o.pose.pitch_rad : o.pose.roll_rad;
          },
          f, 0.05, 20.0);
      ASSERT_LT(max_rate, 0.5 * p.tilt.max_rate_radps) << "rate limit would distort the measurement";
      const std::complex<double> expected = (axis == 0 ? 1.0 : -1.0) * w.tilt_response(2.0 * std::numbers::pi * f);
      expect_match(y, expected, axis == 0 ? "tilt pitch/f_x" : "tilt roll/f_y", f);
    }
  }
}

TEST(Washout, SoftLimitNeverClipsAndIsSmooth) {
  // L tanh(x/L): slope 1 at 0, strictly inside +-L, monotonic.
  EXPECT_NEAR(soft_limit(1e-6, 0.1), 1e-6, 1e-15);
  double prev = -1.0;
  for (double x = -10.0; x <= 10.0; x += 0.01) {
    const double y = soft_limit(x, 0.1);
    if (std::abs(x) < 0.5) {
      EXPECT_LT(std::abs(y), 0.1);  // strictly inside (tanh rounds to 1 beyond ~19 L)
    }
    EXPECT_LE(std::abs(y), 0.1);
    EXPECT_GE(y, prev);
    prev = y;
  }
  EXPECT_EQ(soft_limit(3.0, kNoLimit), 3.0);
}
