#include "afcs/afcs.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace hsim::afcs {
namespace {

double clamp(double v, double lo, double hi) noexcept { return std::min(std::max(v, lo), hi); }

double wrap_pi(double a) noexcept {
  a = std::remainder(a, 2.0 * std::numbers::pi);
  return a <= -std::numbers::pi ? a + 2.0 * std::numbers::pi : a;
}

// Moves `x` towards `target` by at most rate * dt.
double rate_limit(double x, double target, double rate, double dt) noexcept {
  const double step = rate * dt;
  return x + clamp(target - x, -step, step);
}

constexpr std::array<double, kAxes> kControlMin{-1.0, -1.0, 0.0, -1.0};
constexpr std::array<double, kAxes> kControlMax{1.0, 1.0, 1.0, 1.0};

bool finite(const Sensors& s) noexcept {
  return std::isfinite(s.roll_rad) && std::isfinite(s.pitch_rad) && std::isfinite(s.heading_rad) &&
         std::isfinite(s.p_radps) && std::isfinite(s.q_radps) && std::isfinite(s.r_radps) &&
         std::isfinite(s.airspeed_mps) && std::isfinite(s.baro_altitude_m) && std::isfinite(s.radar_height_m) &&
         std::isfinite(s.climb_rate_mps);
}

}  // namespace

std::array<double, kAxes> mix(const Params& p, const PilotInput& pilot, const std::array<double, kAxes>& trim,
                              const std::array<double, kAxes>& series) noexcept {
  std::array<double, kAxes> c{};
  for (int a = 0; a < kAxes; ++a) {
    const double base = p.backdriven_sticks ? pilot.stick[a] : pilot.stick[a] + trim[a];
    c[a] = clamp(base + series[a], kControlMin[a], kControlMax[a]);
  }
  return c;
}

State initial_state(const Params& p, const PilotInput& pilot, const Sensors& s) noexcept {
  State st;
  for (int a = 0; a < kAxes; ++a) st.trim[a] = p.backdriven_sticks ? pilot.stick[a] : 0.0;
  st.series.fill(0.0);
  st.theta_ref_rad = s.pitch_rad;
  st.phi_ref_rad = s.roll_rad;
  st.psi_ref_rad = s.heading_rad;
  st.alt_ref_m = s.baro_altitude_m;
  st.v_ref_mps = s.airspeed_mps;
  return st;
}

Output step(const Params& p, State& st, const ModeRequest& modes, const PilotInput& pilot, const Sensors& s,
            double dt_s) noexcept {
  const Gains& g = p.gains;
  const Limits& lim = p.limits;
  const bool ok = finite(s) && std::isfinite(dt_s) && dt_s > 0.0;

  // --- Mode logic. Every engagement synchronises its reference to the
  // present value (no step on engagement); bad sensor data drops all modes.
  const bool want_sas = ok && modes.sas;
  const bool want_att = want_sas && modes.attitude_hold && !s.weight_on_wheels;
  const bool want_alt = ok && modes.altitude_hold && !s.weight_on_wheels && (!modes.altitude_radar || s.radar_valid);
  const bool want_hdg = ok && modes.heading_hold && !s.weight_on_wheels;
  const bool want_ias = want_att && modes.airspeed_hold;
  const double alt_now = modes.altitude_radar ? s.radar_height_m : s.baro_altitude_m;
  if (want_att && !st.att_engaged) {
    st.theta_ref_rad = s.pitch_rad;
    st.phi_ref_rad = s.roll_rad;
  }
  if (want_alt && !st.alt_engaged) {
    st.alt_ref_m = alt_now;
    st.alt_int = 0.0;
  }
  if (want_hdg && !st.hdg_engaged) {
    st.psi_ref_rad = s.heading_rad;
    st.psi_int = 0.0;
  }
  if (want_ias && !st.ias_engaged) {
    st.v_ref_mps = s.airspeed_mps;
    st.v_int = 0.0;
  }
  st.sas_engaged = want_sas;
  st.att_engaged = want_att;
  st.alt_engaged = want_alt;
  st.hdg_engaged = want_hdg;
  st.ias_engaged = want_ias;

  // The pilot flying with trim release held (or beeping) moves the attitude
  // references with the aircraft: the AFCS then retains the new attitude.
  if (pilot.trim_release) {
    st.theta_ref_rad = s.pitch_rad;
    st.phi_ref_rad = s.roll_rad;
    st.psi_ref_rad = s.heading_rad;
    st.psi_int = 0.0;
  }
  if (ok) {
    st.theta_ref_rad -= static_cast<double>(pilot.beep[0]) * 0.035 * dt_s;  // 2 deg/s beep attitude rate
    st.phi_ref_rad += static_cast<double>(pilot.beep[1]) * 0.035 * dt_s;
  }

  // --- Series commands (fast, limited authority).
  std::array<double, kAxes> target{0.0, 0.0, 0.0, 0.0};
  if (want_sas) {
    // Yaw-rate washout: r_hp = r - lowpass(r).
    const double a = dt_s / (g.yaw_washout_s + dt_s);
    st.yaw_washout += a * (s.r_radps - st.yaw_washout);
    const double r_hp = s.r_radps - st.yaw_washout;
    target[kLon] = g.k_q * s.q_radps;
    target[kLat] = -g.k_p * s.p_radps;
    target[kPedal] = -g.k_r * r_hp;
  }
  double theta_ref = st.theta_ref_rad;
  double phi_ref = st.phi_ref_rad;
  if (want_ias) {
    const double ev = st.v_ref_mps - s.airspeed_mps;  // too slow -> nose down
    st.v_int = clamp(st.v_int + ev * dt_s, -50.0, 50.0);
    theta_ref = clamp(st.theta_ref_rad - g.k_v * ev - g.k_v_i * st.v_int, st.theta_ref_rad - g.max_pitch_ref_rad,
                      st.theta_ref_rad + g.max_pitch_ref_rad);
  }
  if (want_hdg) {
    const double epsi = wrap_pi(st.psi_ref_rad - s.heading_rad);
    if (s.airspeed_mps >= g.heading_handover_mps) {
      // Bank about the roll attitude held at engagement (the trimmed roll
      // angle is not zero with a tail rotor), proportional to heading error.
      phi_ref = st.phi_ref_rad + clamp(g.k_psi_bank * epsi, -g.max_bank_rad, g.max_bank_rad);
      st.psi_int = 0.0;
    } else if (!pilot.hands_on_pedals) {
      st.psi_int = clamp(st.psi_int + epsi * dt_s, -1.0, 1.0);
      target[kPedal] += g.k_psi_pedal * epsi + g.k_psi_pedal_i * st.psi_int;
    }
  }
  if (want_att) {
    target[kLon] += g.k_theta * (s.pitch_rad - theta_ref);  // nose above reference -> forward stick
    target[kLat] += g.k_phi * (phi_ref - s.roll_rad);       // rolled left of reference -> right stick
  }
  if (want_alt && !pilot.hands_on_collective) {
    const double eh = st.alt_ref_m - alt_now;
    st.alt_int = clamp(st.alt_int + eh * dt_s, -200.0, 200.0);
    target[kCollective] = g.k_h * eh + g.k_h_i * st.alt_int - g.k_hdot * s.climb_rate_mps;
  }

  // Saturate to authority; modes that dropped out fade their command to zero
  // at a bounded rate instead of stepping.
  const double fade_rate = 1.0 / std::max(lim.fade_s, 1e-3);
  for (int ax = 0; ax < kAxes; ++ax) {
    const double auth = lim.series_authority[ax];
    const double want = clamp(target[ax], -auth, auth);
    if (std::abs(target[ax]) > auth) ++st.series_saturations[ax];
    const bool axis_active = (ax == kCollective) ? want_alt : want_sas;
    st.series[ax] = axis_active ? want : rate_limit(st.series[ax], 0.0, auth * fade_rate, dt_s);
    if (!std::isfinite(st.series[ax])) st.series[ax] = 0.0;
  }

  // --- Parallel trim: slowly re-centres the series actuators while a hold is
  // engaged (so they keep their authority), and follows beep trim.
  for (int ax = 0; ax < kAxes; ++ax) {
    const bool hold = (ax == kLon || ax == kLat) ? want_att : (ax == kCollective ? want_alt : want_hdg);
    double target_trim = st.trim[ax];
    if (hold) target_trim = st.trim[ax] + st.series[ax];
    if (!hold && (ax == kLon || ax == kLat) && pilot.beep[ax] != 0) {
      target_trim = st.trim[ax] + static_cast<double>(pilot.beep[ax]) * lim.beep_rate_per_s * dt_s;
    }
    const double lo = p.backdriven_sticks ? lim.trim_min[ax] : -1.0;
    const double hi = p.backdriven_sticks ? lim.trim_max[ax] : 1.0;
    if (p.backdriven_sticks && pilot.trim_release && (ax == kLon || ax == kLat)) {
      // Cyclic force-trim release with back-driven sticks: the trim point
      // (the loader's spring centre) follows the stick while it is held, so
      // the stick stays where the pilot lets go of the button.
      if (hold) st.series[ax] += st.trim[ax] - clamp(pilot.stick[ax], lo, hi);
      st.trim[ax] = clamp(pilot.stick[ax], lo, hi);
      continue;
    }
    const double moved = rate_limit(st.trim[ax], clamp(target_trim, lo, hi), lim.trim_rate_per_s[ax], dt_s);
    // Whatever the trim moved is taken off the series command: the sum is
    // unchanged, so trim follow-up itself causes no transient.
    if (hold) st.series[ax] -= moved - st.trim[ax];
    st.trim[ax] = moved;
  }

  Output out;
  out.series = st.series;
  for (int ax = 0; ax < kAxes; ++ax) out.trim[ax] = p.backdriven_sticks ? st.trim[ax] : pilot.stick[ax] + st.trim[ax];
  out.control = mix(p, pilot, st.trim, st.series);
  out.sas = want_sas;
  out.attitude = want_att;
  out.altitude = want_alt;
  out.heading = want_hdg;
  out.airspeed = want_ias;
  return out;
}

}  // namespace hsim::afcs
