#include "loading/force_feel.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace hsim::loading {

common::Validation validate(const AxisParams& p) {
  const std::string k = p.name + ".";
  const auto bad = [&](const char* key, const char* why) { return common::ParamError{k + key, why}; };
  if (!(p.max_m > p.min_m)) return bad("max_m", "must be > min_m");
  if (!(p.gradient_N_per_m >= 0.0)) return bad("gradient_N_per_m", "must be >= 0");
  if (!(p.breakout_N >= 0.0)) return bad("breakout_N", "must be >= 0");
  if (!(p.breakout_width_m > 0.0)) return bad("breakout_width_mm", "must be > 0");
  if (!(p.friction_N >= 0.0)) return bad("friction_N", "must be >= 0");
  if (!(p.damping_Ns_per_m >= 0.0)) return bad("damping_Ns_per_m", "must be >= 0");
  if (!(p.mass_kg > 0.0)) return bad("mass_kg", "must be > 0");
  if (!(p.soft_stop_margin_m >= 0.0 && 2.0 * p.soft_stop_margin_m < p.max_m - p.min_m))
    return bad("soft_stop_margin_m", "must be >= 0 and leave travel");
  if (!(p.soft_stop_gradient_N_per_m >= 0.0)) return bad("soft_stop_gradient_N_per_m", "must be >= 0");
  if (!(p.trim_rate_mps >= 0.0)) return bad("trim_rate_mps", "must be >= 0");
  if (p.detent_count > p.detents.size()) return bad("detent", "at most 4");
  for (std::size_t i = 0; i < p.detent_count; ++i)
    if (!(p.detents[i].width_m > 0.0)) return bad("detent.width_m", "must be > 0");
  return {};
}

void ForceFeelAxis::reset(double position_m, double trim_m) noexcept {
  x_ = std::clamp(position_m, p_.min_m, p_.max_m);
  trim_ = std::clamp(trim_m, p_.min_m, p_.max_m);
  v_ = 0.0;
  stuck_ = true;
  out_ = AxisOutput{};
  out_.position_m = x_;
  out_.trim_m = trim_;
}

double ForceFeelAxis::static_force_N(double x, double trim) const noexcept {
  const double d = x - trim;
  double f = p_.gradient_N_per_m * d + p_.breakout_N * std::clamp(d / p_.breakout_width_m, -1.0, 1.0);
  const double hi = p_.max_m - p_.soft_stop_margin_m, lo = p_.min_m + p_.soft_stop_margin_m;
  if (x > hi) f += p_.soft_stop_gradient_N_per_m * (x - hi);
  if (x < lo) f -= p_.soft_stop_gradient_N_per_m * (lo - x);
  for (std::size_t i = 0; i < p_.detent_count; ++i) {
    const Detent& dt = p_.detents[i];
    const double e = x - dt.position_m;
    if (std::abs(e) < dt.width_m) f += dt.force_N * std::sin(std::numbers::pi * e / dt.width_m);
  }
  return f;
}

void ForceFeelAxis::substep(const AxisInput& in, double h) noexcept {
  // Trim point.
  if (!in.passive) {
    if (in.trim_release) {
      trim_ = x_;
    } else {
      double rate = p_.trim_rate_mps * static_cast<double>(std::clamp(in.beep, -1, 1));
      const double lim = p_.afcs_trim_limit_mps;
      if (in.afcs_trim_position_valid) {
        rate += std::clamp((in.afcs_trim_position_m - trim_) / h, -lim, lim);
      } else {
        rate += std::clamp(in.afcs_trim_rate_mps, -lim, lim);
      }
      trim_ = std::clamp(trim_ + rate * h, p_.min_m, p_.max_m);
    }
  }
  // Spring: none while released (the pilot flies the stick freely) or passive.
  const bool spring = !in.trim_release && !in.passive;
  double f_static = 0.0;
  if (spring) {
    f_static = static_force_N(x_, trim_);
  } else {
    const double hi = p_.max_m - p_.soft_stop_margin_m, lo = p_.min_m + p_.soft_stop_margin_m;
    if (x_ > hi) f_static += p_.soft_stop_gradient_N_per_m * (x_ - hi);
    if (x_ < lo) f_static -= p_.soft_stop_gradient_N_per_m * (lo - x_);
  }
  const double f_net = in.pilot_force_N + (in.passive ? 0.0 : in.extra_force_N) - f_static;
  const double fc = p_.friction_N;
  const double m = p_.mass_kg, c = p_.damping_Ns_per_m;
  // Karnopp: at rest, stay stuck while the applied force is within friction.
  const double v_eps = 1e-6;
  if (std::abs(v_) < v_eps && std::abs(f_net) <= fc) {
    v_ = 0.0;
    stuck_ = true;
  } else {
    stuck_ = false;
    const double dir = std::abs(v_) >= v_eps ? std::copysign(1.0, v_) : std::copysign(1.0, f_net);
    // Semi-implicit in the damping: v+ = (v + h (F_net - F_c dir) / m) / (1 + h c / m).
    double v_new = (v_ + h * (f_net - fc * dir) / m) / (1.0 + h * c / m);
    // Friction may stop the stick but never reverse it within a step.
    if (v_new * dir < 0.0) {
      v_new = 0.0;
      stuck_ = true;
    }
    v_ = v_new;
  }
  x_ += v_ * h;
  out_.at_stop = false;
  if (x_ > p_.max_m) {
    x_ = p_.max_m;
    v_ = std::min(v_, 0.0);
    out_.at_stop = true;
  } else if (x_ < p_.min_m) {
    x_ = p_.min_m;
    v_ = std::max(v_, 0.0);
    out_.at_stop = true;
  }
  out_.static_force_N = f_static;
  out_.feel_force_N = -(f_static + c * v_) - (stuck_ ? std::clamp(f_net, -fc, fc) : fc * std::copysign(1.0, v_));
}

void ForceFeelAxis::set_feel(double gradient_N_per_m, double breakout_N, double friction_N,
                             double damping_Ns_per_m) noexcept {
  auto nn = [](double v) { return std::isfinite(v) && v > 0.0 ? v : 0.0; };
  p_.gradient_N_per_m = nn(gradient_N_per_m);
  p_.breakout_N = nn(breakout_N);
  p_.friction_N = nn(friction_N);
  p_.damping_Ns_per_m = nn(damping_Ns_per_m);
}

const AxisOutput& ForceFeelAxis::step(const AxisInput& in, double dt_s) noexcept {
  // Substeps of at most 0.5 ms keep the soft stops (20 kN/m on ~1 kg:
  // 141 rad/s) well inside the stability bound of the semi-implicit scheme.
  const int n = std::max(1, static_cast<int>(std::ceil(dt_s / 0.0005)));
  const double h = dt_s / n;
  for (int i = 0; i < n; ++i) substep(in, h);
  out_.position_m = x_;
  out_.velocity_mps = v_;
  out_.trim_m = trim_;
  out_.stuck = stuck_;
  return out_;
}

LoadingParams default_loading_params() {
  // Cyclic, after the old helicopter military-specification figures as quoted
  // publicly (PPRuNe, "Artificial force on cyclic", 2009, post 3): gradient
  // 0.5-2.0 lb/in over the first inch, first-inch force >= breakout +
  // friction, limit force <= 8 lb fore-aft and 7 lb lateral. Here 1.5 lb/in
  // (263 N/m), breakout 0.5 lb and friction 0.5 lb (2.2 N each): first inch
  // 2.0 lb >= 1.0 lb; full travel 0.12 m -> 7.6 lb, 0.10 m -> 6.4 lb.
  LoadingParams p;
  auto& cp = p.axes[0];
  cp.name = "cyclic_pitch";
  cp.min_m = -0.12;
  cp.max_m = 0.12;
  cp.gradient_N_per_m = 263.0;
  cp.breakout_N = 2.2;
  cp.friction_N = 2.2;
  cp.damping_Ns_per_m = 15.0;
  cp.mass_kg = 1.2;
  auto& cr = p.axes[1];
  cr = cp;
  cr.name = "cyclic_roll";
  cr.min_m = -0.10;
  cr.max_m = 0.10;
  auto& co = p.axes[2];
  co.name = "collective";
  co.min_m = 0.0;
  co.max_m = 0.25;
  co.gradient_N_per_m = 0.0;  // friction-held collective, no centring spring
  co.breakout_N = 0.0;
  co.friction_N = 15.0;
  co.damping_Ns_per_m = 40.0;
  co.mass_kg = 2.0;
  auto& pe = p.axes[3];
  pe.name = "pedals";
  pe.min_m = -0.09;
  pe.max_m = 0.09;
  pe.gradient_N_per_m = 1500.0;
  pe.breakout_N = 30.0;
  pe.friction_N = 10.0;
  pe.damping_Ns_per_m = 60.0;
  pe.mass_kg = 4.0;
  return p;
}

ForceFeel::ForceFeel(const LoadingParams& p) noexcept
    : axes_{ForceFeelAxis(p.axes[0]), ForceFeelAxis(p.axes[1]), ForceFeelAxis(p.axes[2]), ForceFeelAxis(p.axes[3])} {
  for (std::size_t i = 0; i < kAxisCount; ++i) {
    // Start at 0 if that is clear of the soft stops, else at the nearest clear point.
    const double mid =
        std::clamp(0.0, p.axes[i].min_m + p.axes[i].soft_stop_margin_m, p.axes[i].max_m - p.axes[i].soft_stop_margin_m);
    axes_[i].reset(mid, mid);
  }
}

const std::array<AxisOutput, kAxisCount>& ForceFeel::step(const std::array<AxisInput, kAxisCount>& in,
                                                          double dt_s) noexcept {
  for (std::size_t i = 0; i < kAxisCount; ++i) out_[i] = axes_[i].step(in[i], dt_s);
  return out_;
}

}  // namespace hsim::loading
