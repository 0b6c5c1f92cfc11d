#pragma once
// The classical washout of Reid & Nahon (UTIAS Report 296, 1985; Nahon &
// Reid, J. Guidance 13(2), 1990): per-axis high-pass filters on specific force
// and angular rate, tilt coordination through a low-pass with a tilt-rate
// limit, scaling and soft limits per channel. Body-axis channels, small-angle
// form: the specific-force deviation from 1 g drives the translational
// filters directly.
#include <array>

#include "motion/filters.hpp"
#include "motion/head_cue.hpp"
#include "motion/params.hpp"

namespace hsim::motion {

// Platform pose relative to neutral: position of the platform origin in the
// base frame (x fwd, y right, z down) and attitude (3-2-1 Euler angles).
struct PlatformPose {
  Vec3 position_m = Vec3::Zero();
  double roll_rad = 0.0;
  double pitch_rad = 0.0;
  double yaw_rad = 0.0;
  std::array<double, 6> as_array() const noexcept {
    return {position_m.x(), position_m.y(), position_m.z(), roll_rad, pitch_rad, yaw_rad};
  }
};

struct WashoutOutput {
  PlatformPose pose;                   // soft-limited command pose
  Vec3 accel_cue_mps2 = Vec3::Zero();  // high-passed translational acceleration (platform)
  double tilt_roll_rad = 0.0;          // tilt-coordination part of the attitude
  double tilt_pitch_rad = 0.0;
  double tilt_roll_rate_radps = 0.0;
  double tilt_pitch_rate_radps = 0.0;
  // Specific force the pilot feels on the platform, body axes, small angles:
  // high-passed acceleration plus the tilted gravity vector.
  Vec3 platform_specific_force_mps2 = Vec3::Zero();
};

class ClassicalWashout {
 public:
  explicit ClassicalWashout(const WashoutParams& p) noexcept;
  void reset() noexcept;
  // Reset for a start with the vehicle already accelerating or rotating:
  // every washed-out channel (zero DC gain) starts in its steady state for
  // this cue, so a sustained input gives no onset kick at engage; the tilt
  // low-pass starts settled and the tilt itself ramps from 0 at the rate limit.
  void reset(const HeadCue& cue, double dt_s) noexcept;
  const WashoutOutput& step(const HeadCue& cue, double dt_s) noexcept;
  const WashoutOutput& output() const noexcept { return out_; }
  const WashoutParams& params() const noexcept { return p_; }

  // Linear transfer functions of the configured channels (for tests and
  // plots): specific force -> position, rate -> angle, specific force -> tilt.
  std::complex<double> translation_position_response(int axis, double omega_radps) const noexcept;
  std::complex<double> rotation_angle_response(int axis, double omega_radps) const noexcept;
  std::complex<double> tilt_response(double omega_radps) const noexcept;

 private:
  WashoutParams p_;
  std::array<Cascade<2>, 3> pos_{};  // H(s)/s^2
  std::array<Cascade<2>, 3> acc_{};  // H(s)
  std::array<Cascade<1>, 3> ang_{};  // H(s)/s
  std::array<Cascade<1>, 2> tilt_lp_{};
  double tilt_roll_ = 0.0, tilt_pitch_ = 0.0;
  WashoutOutput out_{};
  void channel_inputs(const HeadCue& cue, Vec3& u_trans, Vec3& u_tilt, Vec3& w_euler) const noexcept;
};

// L tanh(x / L): smooth, odd, slope 1 at 0, never reaches L. L <= 0 or
// infinite: x unchanged.
double soft_limit(double x, double limit) noexcept;

}  // namespace hsim::motion
