#include "motion/motion_system.hpp"

#include <algorithm>
#include <cmath>

namespace hsim::motion {

namespace {
bool finite(const Vec3& v) noexcept { return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z()); }
const char* check(const HeadCueInput& v) noexcept {
  if (!finite(v.accel_body_mps2)) return "vehicle.accel_body_mps2 not finite";
  if (!finite(v.alpha_body_radps2)) return "vehicle.alpha_body_radps2 not finite";
  if (!finite(v.body.omega_body_radps)) return "vehicle.body.omega_body_radps not finite";
  if (!std::isfinite(v.body.q_world_body.coeffs().sum()) || v.body.q_world_body.coeffs().norm() < 0.5)
    return "vehicle.body.q_world_body not a unit quaternion";
  return nullptr;
}
}  // namespace

MotionSystem::MotionSystem(const MotionParams& p) noexcept
    : p_(p), kin_(p.geometry), washout_(p.washout), safety_(p.safety) {
  lim_.lo = p_.geometry.min_length_m + p_.limits.margin_m;
  lim_.hi = p_.geometry.max_length_m - p_.limits.margin_m;
  lim_.v_max = p_.limits.max_speed_mps;
  lim_.a_max = p_.limits.max_accel_mps2;
  park_.fill(std::min(lim_.lo + p_.limits.park_offset_m, lim_.hi));
  neutral_ = kin_.neutral_lengths();
  shaper_.reset(park_);
  out_.length_m = park_;
  out_.pose = kin_.forward(park_).pose;
  profile_from_ = park_;
}

const MotionOutput& MotionSystem::step(const MotionInput& in, double dt_s) noexcept {
  const char* bad = check(in.vehicle);
  SafetyInputs si;
  si.command = in.command;
  si.fresh_state = in.fresh_state && bad == nullptr;
  if (bad != nullptr) {
    out_.status = MotionStatus::kNonFiniteInput;
    out_.status_text = bad;
    si.command.fault = true;
  }
  // "At target" refers to the profile target of the previous step.
  double worst = 0.0;
  const SafetyState before = safety_.state();
  const Lengths& x = shaper_.position();
  const Lengths& goal = (before == SafetyState::kEngaging) ? neutral_ : park_;
  for (std::size_t i = 0; i < 6; ++i) worst = std::max(worst, std::abs(x[i] - goal[i]));
  si.at_target = worst <= p_.safety.settle_tolerance_m;

  const SafetyState s = safety_.step(si, dt_s);
  if (bad == nullptr) out_.cue = head_cue(in.vehicle, p_.head_position_body_m, p_.washout.gravity_mps2);
  if (safety_.entered_this_step()) {
    profile_from_ = shaper_.position();
    // Start the cueing from neutral without an onset kick from a cue that is
    // already present (sustained acceleration or rate at engage).
    if (s == SafetyState::kEngaged) washout_.reset(out_.cue, dt_s);
  }
  Lengths target = park_;
  switch (s) {
    case SafetyState::kOff:
    case SafetyState::kStandby:
    case SafetyState::kFault: target = park_; break;
    case SafetyState::kEngaging: {
      const double k = safety_.profile();
      for (std::size_t i = 0; i < 6; ++i) target[i] = profile_from_[i] + k * (neutral_[i] - profile_from_[i]);
      break;
    }
    case SafetyState::kEngaged: {
      const WashoutOutput& w = washout_.step(out_.cue, dt_s);
      out_.washout = w;
      out_.cue_pose = w.pose;
      target = kin_.inverse(w.pose);
      break;
    }
    case SafetyState::kParking: {
      const double k = safety_.profile();
      for (std::size_t i = 0; i < 6; ++i) target[i] = profile_from_[i] + k * (park_[i] - profile_from_[i]);
      break;
    }
  }
  if (s != SafetyState::kEngaged) out_.cue_pose = PlatformPose{};

  const Lengths& l = shaper_.step(target, lim_, dt_s);
  out_.length_m = l;
  out_.velocity_mps = shaper_.velocity();
  out_.accel_mps2 = shaper_.acceleration();
  out_.shaper_limited = shaper_.limited();
  for (std::size_t i = 0; i < 6; ++i) out_.stroke_m[i] = l[i] - p_.geometry.min_length_m;
  const StewartKinematics::ForwardResult fk = kin_.forward(l, out_.pose, 20, 1e-10);
  if (fk.converged) {
    out_.pose = fk.pose;
  } else if (bad == nullptr) {
    out_.status = MotionStatus::kKinematicsFailed;
    out_.status_text = "pose: forward kinematics did not converge";
  }
  if (bad == nullptr && fk.converged) {
    out_.status = MotionStatus::kOk;
    out_.status_text = "ok";
  }
  out_.state = s;
  out_.park_reason = safety_.park_reason();
  out_.output_enabled = s != SafetyState::kOff;
  return out_;
}

}  // namespace hsim::motion
