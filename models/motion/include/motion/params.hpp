#pragma once
// Parameters of the motion system, loaded and validated once (config/
// motion_config.cpp reads them from the rig file's [motion] section).
#include <array>
#include <limits>
#include <string>

#include "common/frames.hpp"
#include "common/units.hpp"
#include "common/param_error.hpp"

namespace hsim::motion {

using frames::Vec3;

inline constexpr double kNoLimit = std::numeric_limits<double>::infinity();

// One translational axis of the classical washout (specific force in,
// platform position out). order 2: s^2/(s^2 + 2 zeta omega s + omega^2);
// order 3: that times s/(s + omega_b). The position is the double integral of
// the filtered acceleration, realised directly as H(s)/s^2 (no drift).
struct TranslationalChannel {
  double scale = 1.0;            // gain on the specific-force deviation
  double limit_mps2 = kNoLimit;  // soft limit (tanh) of the scaled input
  int order = 3;                 // 2 or 3
  double omega_radps = 1.25;
  double zeta = 0.707;
  double omega_b_radps = 0.125;  // first-order break (order 3 only)
};

// One rotational axis: angular rate in, platform angle out. order 1:
// s/(s + omega); order 2: s^2/(s^2 + 2 zeta omega s + omega^2) on the Euler
// rate, integrated once (realised as H(s)/s).
struct RotationalChannel {
  double scale = 1.0;
  double limit_radps = kNoLimit;
  int order = 2;
  double omega_radps = 5.0;
  double zeta = 1.0;
};

// Tilt coordination: sustained longitudinal/lateral specific force becomes a
// platform tilt through a second-order low-pass, a maximum tilt (soft) and a
// tilt-rate limit kept below the vestibular rotation threshold.
struct TiltCoordination {
  bool enabled = true;
  double scale = 1.0;
  double omega_radps = 1.25;
  double zeta = 1.0;
  double max_tilt_rad = units::deg_to_rad(15.0);
  double max_rate_radps = units::deg_to_rad(3.0);
};

struct WashoutParams {
  std::array<TranslationalChannel, 3> translation{};  // x (surge), y (sway), z (heave)
  std::array<RotationalChannel, 3> rotation{};        // roll, pitch, yaw
  TiltCoordination tilt{};
  // Soft limits on the platform pose (m, rad), applied to the washout output.
  std::array<double, 6> pose_limit{kNoLimit, kNoLimit, kNoLimit, kNoLimit, kNoLimit, kNoLimit};
  double gravity_mps2 = 9.80665;
};

// Stewart platform. Base frame: x forward, y right, z down, origin at the
// centroid of the base joints. Platform frame: same axes, origin at the
// centroid of the platform joints (the rotation centre of the poses). In the
// neutral pose the platform origin is at (0, 0, -neutral_height_m) in the
// base frame.
struct StewartGeometry {
  std::array<Vec3, 6> base_joint_m{};
  std::array<Vec3, 6> platform_joint_m{};
  double neutral_height_m = 0.5;
  double min_length_m = 0.0;  // joint-to-joint length, fully retracted
  double max_length_m = 0.0;  // fully extended
};

struct ActuatorLimits {
  double margin_m = 0.005;  // commands stay this far inside the stroke
  double max_speed_mps = 0.3;
  double max_accel_mps2 = 4.0;
  double park_offset_m = 0.005;  // park length = min_length + margin + park_offset
};

struct SafetyParams {
  double engage_time_s = 5.0;         // soft start from park to neutral
  double park_time_s = 3.0;           // soft park from anywhere to park
  double watchdog_timeout_s = 0.100;  // no fresh vehicle state for this long -> park
  double settle_tolerance_m = 1e-4;   // "arrived" when every actuator is this close
};

struct MotionParams {
  Vec3 head_position_body_m = Vec3::Zero();  // pilot's head from the CG, body FRD
  WashoutParams washout{};
  StewartGeometry geometry{};
  ActuatorLimits limits{};
  SafetyParams safety{};
};

// A small 6-DOF electric platform (semi-regular hexagon): see README.md for
// the derivation of the numbers.
struct HexagonSpec {
  double base_radius_m = 0.60;
  double platform_radius_m = 0.40;
  double base_pair_angle_rad = units::deg_to_rad(15.0);      // angle between the two joints of a base pair
  double platform_pair_angle_rad = units::deg_to_rad(15.0);  // same on the platform
  double neutral_height_m = 0.55;
  double stroke_m = 0.25;
};
StewartGeometry semi_regular_hexagon(const HexagonSpec& spec);

MotionParams default_motion_params();

// Returns an empty string if valid, else "key: what is wrong".
common::Validation validate(const MotionParams& p);

}  // namespace hsim::motion
