#include "pilot/pilot.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace hsim::pilot {
namespace {

constexpr double kG = 9.80665;

double clamp(double v, double lo, double hi) noexcept { return std::min(std::max(v, lo), hi); }
double wrap_pi(double a) noexcept {
  a = std::remainder(a, 2.0 * std::numbers::pi);
  return a <= -std::numbers::pi ? a + 2.0 * std::numbers::pi : a;
}

struct Target {
  double x, y, h;       // position (guidance frame) and wheel height over deck
  double vx_ff, vy_ff;  // feed-forward velocity of the target
  double climb_ff;      // feed-forward climb rate
  double v_max;         // horizontal speed limit towards the target
};

void enter(State& st, Phase ph) noexcept {
  st.phase = ph;
  st.phase_time_s = 0.0;
  st.settled_time_s = 0.0;
}

double hover_x(const Params& p) noexcept { return p.approach == Approach::kStern ? p.stern_hover_x_m : 0.0; }
double hover_y(const Params& p) noexcept { return p.approach == Approach::kStern ? 0.0 : p.port_hover_y_m; }

}  // namespace

const char* to_string(Phase p) noexcept {
  switch (p) {
    case Phase::kApproach: return "approach";
    case Phase::kStationKeep: return "station-keep";
    case Phase::kTranslate: return "translate";
    case Phase::kHoverOverSpot: return "hover-over-spot";
    case Phase::kWaitForPeriod: return "wait-for-period";
    case Phase::kDescend: return "descend";
    case Phase::kTouchdown: return "touchdown";
    case Phase::kOnDeck: return "on-deck";
    case Phase::kWaveOff: return "wave-off";
    case Phase::kCount: break;
  }
  return "?";
}

Command step(const Params& p, const Trim& trim, State& st, const Situation& s, double dt) noexcept {
  Command cmd;
  const double x = s.rel_position_m[0], y = s.rel_position_m[1];
  const double vx = s.rel_velocity_mps[0], vy = s.rel_velocity_mps[1];
  const double climb = -s.rel_velocity_mps[2];
  const double h = s.height_over_deck_m;
  if (!st.started) {
    st.started = true;
    st.collective = trim.stick[2];
    st.target_x_m = x;
    st.target_y_m = y;
    st.target_h_m = h;
    st.target_v = {vx, vy};
  }
  st.phase_time_s += dt;

  // ---- Guidance: the target of the present phase, and phase transitions.
  const double hx = hover_x(p), hy = hover_y(p);
  const double speed_rel = std::hypot(vx, vy);
  auto settled_at = [&](double tx, double ty, double th) {
    return std::hypot(x - tx, y - ty) < p.settle_position_m && std::abs(h - th) < 1.0 &&
           speed_rel < p.settle_speed_mps && std::abs(climb) < 0.5;
  };
  Target t{hx, hy, p.hover_height_m, 0.0, 0.0, 0.0, p.approach_speed_mps};
  if (s.wheels_in_contact > 0 && st.phase != Phase::kTouchdown && st.phase != Phase::kOnDeck &&
      st.phase != Phase::kWaveOff) {
    enter(st, Phase::kTouchdown);
  }
  switch (st.phase) {
    case Phase::kApproach: {
      const double d = std::hypot(x - hx, y - hy);
      if (d < 3.0 * p.settle_position_m) enter(st, Phase::kStationKeep);
      break;
    }
    case Phase::kStationKeep:
      t.v_max = 2.0;
      st.settled_time_s = settled_at(hx, hy, p.hover_height_m) ? st.settled_time_s + dt : 0.0;
      if (st.settled_time_s >= p.station_time_s) {
        enter(st, Phase::kTranslate);
        st.target_x_m = hx;
        st.target_y_m = hy;
        st.target_h_m = p.hover_height_m;
      }
      break;
    case Phase::kTranslate: {
      // A target point moving from the hover point to over the spot.
      const double dx = -st.target_x_m, dy = -st.target_y_m;
      const double d = std::hypot(dx, dy);
      const double stepd = std::min(d, p.translate_speed_mps * dt);
      if (d > 1e-9) {
        st.target_x_m += dx / d * stepd;
        st.target_y_m += dy / d * stepd;
      }
      st.target_h_m += clamp(p.over_spot_height_m - st.target_h_m, -0.5 * dt, 0.5 * dt);
      t = {st.target_x_m,
           st.target_y_m,
           st.target_h_m,
           d > 1e-9 ? dx / d * stepd / dt : 0.0,
           d > 1e-9 ? dy / d * stepd / dt : 0.0,
           0.0,
           2.0};
      if (d < 1e-6) enter(st, Phase::kHoverOverSpot);
      break;
    }
    case Phase::kHoverOverSpot:
    case Phase::kWaitForPeriod:
      t = {0.0, 0.0, p.over_spot_height_m, 0.0, 0.0, 0.0, 1.0};
      st.settled_time_s = settled_at(0.0, 0.0, p.over_spot_height_m) ? st.settled_time_s + dt : 0.0;
      if (st.phase == Phase::kHoverOverSpot && st.settled_time_s >= p.station_time_s) {
        enter(st, Phase::kWaitForPeriod);
        st.settled_time_s = p.station_time_s;
      }
      if (st.phase == Phase::kWaitForPeriod) {
        if (s.landing_period && st.settled_time_s > 0.0) {
          enter(st, Phase::kDescend);
          st.target_h_m = std::min(h, p.over_spot_height_m);
        } else if (st.phase_time_s > p.max_wait_s) {
          enter(st, Phase::kWaveOff);
        }
      }
      break;
    case Phase::kDescend:
      // The target height sinks at the descent rate until below the deck, so
      // the wheels meet a deck that may be rising or falling.
      st.target_h_m = std::max(st.target_h_m - p.descent_rate_mps * dt, -1.0);
      t = {0.0, 0.0, st.target_h_m, 0.0, 0.0, -p.descent_rate_mps, 0.5};
      // Above the decision height the descent is abandoned if the period ends.
      if (!s.landing_period && h > 2.0) enter(st, Phase::kWaitForPeriod);
      break;
    case Phase::kTouchdown:
    case Phase::kOnDeck:
      t = {0.0, 0.0, -1.0, 0.0, 0.0, 0.0, 0.5};
      if (st.phase == Phase::kTouchdown && s.wheels_in_contact >= s.wheels_total) enter(st, Phase::kOnDeck);
      break;
    case Phase::kWaveOff: t = {hx, hy - 20.0, 30.0, 0.0, 0.0, 0.0, 10.0}; break;
    case Phase::kCount: break;
  }
  cmd.phase = st.phase;
  cmd.target_position_m = {t.x, t.y, -t.h};

  // ---- Pilot loops.
  const bool on_deck = st.phase == Phase::kTouchdown || st.phase == Phase::kOnDeck;
  // Horizontal: position -> velocity command (speed-limited, and on the
  // approach limited so that it can stop at the target at approach_decel).
  const double ex = t.x - x, ey = t.y - y;
  const double dist = std::hypot(ex, ey);
  double v_lim = t.v_max;
  if (st.phase == Phase::kApproach) v_lim = std::min(v_lim, std::sqrt(2.0 * p.approach_decel_mps2 * dist));
  double vcx = t.vx_ff + p.k_pos * ex, vcy = t.vy_ff + p.k_pos * ey;
  const double vc = std::hypot(vcx, vcy);
  if (st.phase == Phase::kApproach && dist > 1e-6) {
    vcx = ex / dist * v_lim;
    vcy = ey / dist * v_lim;
  } else if (vc > v_lim) {
    vcx *= v_lim / vc;
    vcy *= v_lim / vc;
  }
  // Velocity -> acceleration (PI), limited by the attitude limits.
  const double evx = vcx - vx, evy = vcy - vy;
  const double amax_x = kG * std::tan(p.max_pitch_rad), amax_y = kG * std::tan(p.max_bank_rad);
  if (!on_deck) {
    st.vel_int[0] = clamp(st.vel_int[0] + p.k_vel_i * evx * dt, -amax_x, amax_x);
    st.vel_int[1] = clamp(st.vel_int[1] + p.k_vel_i * evy * dt, -amax_y, amax_y);
  }
  const double ax = clamp(p.k_vel * evx + st.vel_int[0], -amax_x, amax_x);
  const double ay = clamp(p.k_vel * evy + st.vel_int[1], -amax_y, amax_y);
  // Into the aircraft's heading axes.
  const double dpsi = wrap_pi(s.heading_rad - s.ship_heading_rad);
  const double abx = std::cos(dpsi) * ax + std::sin(dpsi) * ay;
  const double aby = -std::sin(dpsi) * ax + std::cos(dpsi) * ay;
  double theta_cmd =
      clamp(trim.pitch_rad - abx / kG, trim.pitch_rad - p.max_pitch_rad, trim.pitch_rad + p.max_pitch_rad);
  double phi_cmd = clamp(trim.roll_rad + aby / kG, trim.roll_rad - p.max_bank_rad, trim.roll_rad + p.max_bank_rad);
  if (on_deck) {
    theta_cmd = s.pitch_rad;  // let the aircraft sit on its wheels
    phi_cmd = s.roll_rad;
  }
  // Attitude -> cyclic.
  if (!on_deck) {
    st.att_int[0] = clamp(st.att_int[0] + p.k_att_i * (s.pitch_rad - theta_cmd) * dt, -0.5, 0.5);
    st.att_int[1] = clamp(st.att_int[1] + p.k_att_i * (phi_cmd - s.roll_rad) * dt, -0.5, 0.5);
  }
  double lon = trim.stick[0] + p.k_att * (s.pitch_rad - theta_cmd) + p.k_rate * s.q_radps + st.att_int[0];
  double lat = trim.stick[1] + p.k_att * (phi_cmd - s.roll_rad) - p.k_rate * s.p_radps + st.att_int[1];
  if (on_deck) {
    lon = trim.stick[0];
    lat = trim.stick[1];
  }
  // Vertical: height -> climb rate -> collective (PI about the trim).
  if (on_deck) {
    st.collective = std::max(0.0, st.collective - p.collective_down_rate * dt);
  } else {
    double climb_cmd = clamp(t.climb_ff + p.k_h * (t.h - h), -2.5, 3.0);
    double climb_now = climb;
    // Final metres: hold the sink rate relative to the moving deck, so a
    // rising deck does not add its heave rate to the touchdown speed.
    if (st.phase == Phase::kDescend && std::isfinite(s.height_over_moving_deck_m) &&
        std::isfinite(s.climb_rel_moving_deck_mps) && s.height_over_moving_deck_m < p.flare_height_m) {
      climb_cmd = -p.descent_rate_mps;
      climb_now = s.climb_rel_moving_deck_mps;
    }
    const double ec = climb_cmd - climb_now;
    st.climb_int = clamp(st.climb_int + p.k_climb_i * ec * dt, -0.5, 0.5);
    st.collective = clamp(trim.stick[2] + p.k_climb * ec + st.climb_int, 0.0, 1.0);
  }
  // Heading: the ship's heading, through yaw rate, to the pedals.
  const double epsi = wrap_pi(s.ship_heading_rad - s.heading_rad);
  if (!on_deck) st.psi_int = clamp(st.psi_int + p.k_psi_i * epsi * dt, -0.8, 0.8);
  const double ped = trim.stick[3] + p.k_psi * epsi - p.k_psi_rate * s.r_radps + st.psi_int;

  cmd.stick = {clamp(lon, -1.0, 1.0), clamp(lat, -1.0, 1.0), st.collective, clamp(ped, -1.0, 1.0)};
  if (!std::isfinite(cmd.stick[0]) || !std::isfinite(cmd.stick[1]) || !std::isfinite(cmd.stick[2]) ||
      !std::isfinite(cmd.stick[3])) {
    cmd.stick = trim.stick;
  }
  return cmd;
}

}  // namespace hsim::pilot
