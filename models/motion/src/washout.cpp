#include "motion/washout.hpp"

#include <algorithm>
#include <cmath>

namespace hsim::motion {

double soft_limit(double x, double limit) noexcept {
  if (!(limit > 0.0) || std::isinf(limit)) return x;
  return limit * std::tanh(x / limit);
}

ClassicalWashout::ClassicalWashout(const WashoutParams& p) noexcept : p_(p) {
  for (int i = 0; i < 3; ++i) {
    const TranslationalChannel& t = p_.translation[static_cast<std::size_t>(i)];
    auto& pos = pos_[static_cast<std::size_t>(i)];
    auto& acc = acc_[static_cast<std::size_t>(i)];
    if (t.order == 3) {
      // s^2/(..) * s/(s+wb) / s^2 = 1/(..) * s/(s+wb)
      pos.set(0, resonant2(t.omega_radps, t.zeta));
      pos.set(1, highpass1(t.omega_b_radps));
      acc.set(0, highpass2(t.omega_radps, t.zeta));
      acc.set(1, highpass1(t.omega_b_radps));
    } else {
      pos.set(0, resonant2(t.omega_radps, t.zeta));
      pos.set(1, unity());
      acc.set(0, highpass2(t.omega_radps, t.zeta));
      acc.set(1, unity());
    }
    const RotationalChannel& r = p_.rotation[static_cast<std::size_t>(i)];
    // order 1: s/(s+w) / s = 1/(s+w); order 2: s^2/(..) / s = s/(..)
    ang_[static_cast<std::size_t>(i)].set(0, r.order == 1 ? lag1(r.omega_radps) : bandpass2(r.omega_radps, r.zeta));
  }
  for (auto& lp : tilt_lp_) lp.set(0, lowpass2(p_.tilt.omega_radps, p_.tilt.zeta));
}

void ClassicalWashout::reset() noexcept {
  for (auto& f : pos_) f.reset();
  for (auto& f : acc_) f.reset();
  for (auto& f : ang_) f.reset();
  for (auto& f : tilt_lp_) f.reset();
  tilt_roll_ = tilt_pitch_ = 0.0;
  out_ = WashoutOutput{};
}

void ClassicalWashout::channel_inputs(const HeadCue& cue, Vec3& u_trans, Vec3& u_tilt, Vec3& w_euler) const noexcept {
  const double g = p_.gravity_mps2;
  const Vec3 df = cue.specific_force_body_mps2 - Vec3(0.0, 0.0, -g);
  for (std::size_t i = 0; i < 3; ++i) {
    const TranslationalChannel& t = p_.translation[i];
    u_trans[static_cast<Eigen::Index>(i)] = soft_limit(t.scale * df[static_cast<Eigen::Index>(i)], t.limit_mps2);
  }
  u_tilt = p_.tilt.scale * df;
  Vec3 w;
  for (std::size_t i = 0; i < 3; ++i) {
    const RotationalChannel& r = p_.rotation[i];
    w[static_cast<Eigen::Index>(i)] =
        soft_limit(r.scale * cue.omega_body_radps[static_cast<Eigen::Index>(i)], r.limit_radps);
  }
  const double phi = out_.pose.roll_rad, theta = out_.pose.pitch_rad;
  const double sp = std::sin(phi), cp = std::cos(phi), ct = std::max(std::cos(theta), 1e-3), tt = std::sin(theta) / ct;
  w_euler = Vec3(w.x() + sp * tt * w.y() + cp * tt * w.z(), cp * w.y() - sp * w.z(), (sp * w.y() + cp * w.z()) / ct);
}

void ClassicalWashout::reset(const HeadCue& cue, double dt_s) noexcept {
  reset();
  Vec3 u, ut, we;
  channel_inputs(cue, u, ut, we);
  for (std::size_t i = 0; i < 3; ++i) {
    pos_[i].settle_if_washed_out(u[static_cast<Eigen::Index>(i)], dt_s);
    acc_[i].settle_if_washed_out(u[static_cast<Eigen::Index>(i)], dt_s);
    ang_[i].settle_if_washed_out(we[static_cast<Eigen::Index>(i)], dt_s);
  }
  // The tilt low-pass settles at the sustained cue (DC gain 1); the tilt
  // angle itself stays 0 and ramps.
  tilt_lp_[0].settle(ut.x(), dt_s);
  tilt_lp_[1].settle(ut.y(), dt_s);
}

const WashoutOutput& ClassicalWashout::step(const HeadCue& cue, double dt_s) noexcept {
  const double g = p_.gravity_mps2;
  Vec3 u, ut, we;
  channel_inputs(cue, u, ut, we);

  Vec3 pos = Vec3::Zero();
  for (std::size_t i = 0; i < 3; ++i) {
    pos[static_cast<Eigen::Index>(i)] = pos_[i].step(u[static_cast<Eigen::Index>(i)], dt_s);
    out_.accel_cue_mps2[static_cast<Eigen::Index>(i)] = acc_[i].step(u[static_cast<Eigen::Index>(i)], dt_s);
  }

  // Tilt coordination: f_x = g sin(pitch) (nose up), f_y = -g sin(roll) cos(pitch).
  double tilt_pitch_target = 0.0, tilt_roll_target = 0.0;
  if (p_.tilt.enabled) {
    const double fx = tilt_lp_[0].step(ut.x(), dt_s);
    const double fy = tilt_lp_[1].step(ut.y(), dt_s);
    tilt_pitch_target = soft_limit(std::asin(std::clamp(fx / g, -1.0, 1.0)), p_.tilt.max_tilt_rad);
    tilt_roll_target = soft_limit(-std::asin(std::clamp(fy / g, -1.0, 1.0)), p_.tilt.max_tilt_rad);
  }
  const double max_step = p_.tilt.max_rate_radps * dt_s;
  const double dp = std::clamp(tilt_pitch_target - tilt_pitch_, -max_step, max_step);
  const double dr = std::clamp(tilt_roll_target - tilt_roll_, -max_step, max_step);
  tilt_pitch_ += dp;
  tilt_roll_ += dr;
  out_.tilt_pitch_rate_radps = dp / dt_s;
  out_.tilt_roll_rate_radps = dr / dt_s;
  out_.tilt_pitch_rad = tilt_pitch_;
  out_.tilt_roll_rad = tilt_roll_;

  // Rotational channel: body rates -> Euler rates at the current platform
  // attitude (in channel_inputs), high-passed and integrated.
  const double roll_hp = ang_[0].step(we.x(), dt_s);
  const double pitch_hp = ang_[1].step(we.y(), dt_s);
  const double yaw_hp = ang_[2].step(we.z(), dt_s);

  const auto& L = p_.pose_limit;
  out_.pose.position_m = Vec3(soft_limit(pos.x(), L[0]), soft_limit(pos.y(), L[1]), soft_limit(pos.z(), L[2]));
  out_.pose.roll_rad = soft_limit(roll_hp + tilt_roll_, L[3]);
  out_.pose.pitch_rad = soft_limit(pitch_hp + tilt_pitch_, L[4]);
  out_.pose.yaw_rad = soft_limit(yaw_hp, L[5]);

  const double r = out_.pose.roll_rad, th = out_.pose.pitch_rad;
  out_.platform_specific_force_mps2 =
      out_.accel_cue_mps2 + Vec3(g * std::sin(th), -g * std::sin(r) * std::cos(th), -g * std::cos(r) * std::cos(th));
  return out_;
}

std::complex<double> ClassicalWashout::translation_position_response(int axis, double omega_radps) const noexcept {
  return p_.translation[static_cast<std::size_t>(axis)].scale *
         pos_[static_cast<std::size_t>(axis)].response(omega_radps);
}
std::complex<double> ClassicalWashout::rotation_angle_response(int axis, double omega_radps) const noexcept {
  return p_.rotation[static_cast<std::size_t>(axis)].scale * ang_[static_cast<std::size_t>(axis)].response(omega_radps);
}
std::complex<double> ClassicalWashout::tilt_response(double omega_radps) const noexcept {
  return p_.tilt.scale / p_.gravity_mps2 * tilt_lp_[0].response(omega_radps);
}

}  // namespace hsim::motion
