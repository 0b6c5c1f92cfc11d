#include "ship/deck_monitor.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace hsim::ship {

common::Validation MonitorParams::validate() const {
  using common::ParamError;
  if (!(roll_limit_deg > 0.0 && roll_limit_deg < 45.0)) return ParamError{"roll_limit_deg", "must be in (0, 45)"};
  if (!(pitch_limit_deg > 0.0 && pitch_limit_deg < 45.0)) return ParamError{"pitch_limit_deg", "must be in (0, 45)"};
  if (!(heave_rate_limit_mps > 0.0 && heave_rate_limit_mps < 20.0))
    return ParamError{"heave_rate_limit_mps", "must be in (0, 20)"};
  if (!(min_quiescent_s > 0.0)) return ParamError{"min_quiescent_s", "must be > 0"};
  if (!(roll_period_s > 0.0 && pitch_period_s > 0.0 && heave_period_s > 0.0))
    return ParamError{"", "periods must be > 0"};
  if (!(green_index > 0.0 && green_index <= 1.0)) return ParamError{"green_energy_index", "must be in (0, 1]"};
  return {};
}

const MonitorOutput& DeckMonitor::update(const common::DeckState& deck, double dt) noexcept {
  constexpr double kDeg = 180.0 / std::numbers::pi;
  const frames::Euler e = frames::euler_from_quat(deck.q_world_deck);
  // Rates about the deck's own axes (for small angles, the Euler rates).
  const frames::Vec3 w_deck = deck.q_world_deck.conjugate() * deck.omega_world_radps;
  out_.period_closed = false;
  out_.t_s = t_;
  out_.roll_deg = e.roll_rad * kDeg;
  out_.pitch_deg = e.pitch_rad * kDeg;
  out_.heave_rate_mps = -deck.spot_velocity_ned_mps.z();
  const double heave_acc = -deck.spot_acceleration_ned_mps2.z();
  out_.within_limits = std::abs(out_.roll_deg) <= p_.roll_limit_deg && std::abs(out_.pitch_deg) <= p_.pitch_limit_deg &&
                       std::abs(out_.heave_rate_mps) <= p_.heave_rate_limit_mps;

  auto energy = [](double x, double xd, double period, double limit) {
    const double w = 2.0 * std::numbers::pi / period;
    const double y = xd / w;
    return (x * x + y * y) / (limit * limit);
  };
  const double er = energy(e.roll_rad, w_deck.x(), p_.roll_period_s, p_.roll_limit_deg / kDeg);
  const double ep = energy(e.pitch_rad, w_deck.y(), p_.pitch_period_s, p_.pitch_limit_deg / kDeg);
  const double eh = energy(out_.heave_rate_mps, heave_acc, p_.heave_period_s, p_.heave_rate_limit_mps);
  out_.energy_index = std::max(er, std::max(ep, eh));

  if (out_.within_limits) {
    if (!run_open_) {
      run_open_ = true;
      run_start_s_ = t_;
      run_len_s_ = 0.0;
    }
    run_len_s_ += dt;
    out_.time_within_s += dt;
  } else if (run_open_) {
    run_open_ = false;
    if (run_len_s_ >= p_.min_quiescent_s) {
      out_.period_closed = true;
      out_.closed = QuiescentPeriod{run_start_s_, run_len_s_};
      ++out_.periods_found;
    }
    run_len_s_ = 0.0;
  }
  out_.quiet_for_s = run_open_ ? run_len_s_ : 0.0;
  out_.in_quiescent_period = run_open_ && run_len_s_ >= p_.min_quiescent_s;
  if (!out_.within_limits || out_.energy_index >= 1.0)
    out_.cue = LandingCue::kRed;
  else if (out_.energy_index < p_.green_index)
    out_.cue = LandingCue::kGreen;
  else
    out_.cue = LandingCue::kAmber;
  out_.time_total_s += dt;
  t_ += dt;
  return out_;
}

const MonitorOutput& DeckMonitor::finish() noexcept {
  out_.period_closed = false;
  if (run_open_) {
    run_open_ = false;
    if (run_len_s_ >= p_.min_quiescent_s) {
      out_.period_closed = true;
      out_.closed = QuiescentPeriod{run_start_s_, run_len_s_};
      ++out_.periods_found;
    }
    run_len_s_ = 0.0;
  }
  out_.quiet_for_s = 0.0;
  out_.in_quiescent_period = false;
  return out_;
}

}  // namespace hsim::ship
