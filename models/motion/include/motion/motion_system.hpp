#pragma once
// The whole motion drive for one step: head cue -> classical washout ->
// inverse kinematics -> safety profile -> actuator shaper -> forward
// kinematics of the shaped lengths (the pose actually commanded).
#include <array>
#include <cstdint>

#include "motion/actuator_shaper.hpp"
#include "motion/head_cue.hpp"
#include "motion/params.hpp"
#include "motion/safety.hpp"
#include "motion/stewart.hpp"
#include "motion/washout.hpp"

namespace hsim::motion {

struct MotionInput {
  HeadCueInput vehicle;      // latest vehicle state (CG kinematics + accelerations)
  bool fresh_state = false;  // vehicle is a new sample since the previous step
  SafetyCommand command;
};

enum class MotionStatus : std::uint8_t { kOk = 0, kNonFiniteInput = 1, kKinematicsFailed = 2 };

struct MotionOutput {
  SafetyState state = SafetyState::kOff;
  ParkReason park_reason = ParkReason::kNone;
  bool output_enabled = false;  // false in Off: send nothing to the rig
  Lengths length_m{};           // shaped actuator commands (joint-to-joint)
  Lengths velocity_mps{};
  Lengths accel_mps2{};
  Lengths stroke_m{};           // length - min_length (0 = fully retracted)
  bool shaper_limited = false;  // a limit was binding this step
  PlatformPose pose;            // forward kinematics of length_m
  PlatformPose cue_pose;        // washout pose before the actuator stage
  HeadCue cue;                  // specific force and rate at the head
  WashoutOutput washout;
  MotionStatus status = MotionStatus::kOk;
  const char* status_text = "ok";  // names the quantity on error (static storage)
};

class MotionSystem {
 public:
  explicit MotionSystem(const MotionParams& p) noexcept;
  const MotionOutput& step(const MotionInput& in, double dt_s) noexcept;
  const MotionOutput& output() const noexcept { return out_; }
  const MotionParams& params() const noexcept { return p_; }
  const StewartKinematics& kinematics() const noexcept { return kin_; }
  AxisLimits axis_limits() const noexcept { return lim_; }
  const Lengths& park_lengths() const noexcept { return park_; }
  const Lengths& neutral_lengths() const noexcept { return neutral_; }

 private:
  MotionParams p_;
  StewartKinematics kin_;
  ClassicalWashout washout_;
  SafetyMachine safety_;
  ActuatorShaper<6> shaper_;
  AxisLimits lim_{};
  Lengths park_{}, neutral_{}, profile_from_{};
  MotionOutput out_{};
};

}  // namespace hsim::motion
