#include "mission/judge.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace hsim::mission {

namespace {
// A touchdown harder than this is a crash (about twice the sink speed the
// automatic pilot aims for, and above the 1.5 m/s landing criterion).
constexpr double kCrashSinkSpeed_mps = 3.0;
// Rolled or pitched this far relative to the deck while on it: a roll-over.
constexpr double kCrashAttitude_rad = 0.35;
// A wave-off is over once the wheels are this far above the deck.
constexpr double kWaveOffDone_m = 25.0;

void set_reason(MissionStatus& m, const char* text) noexcept { std::snprintf(m.reason, sizeof m.reason, "%s", text); }
}  // namespace

const char* to_string(MissionResult r) noexcept {
  switch (r) {
    case MissionResult::kInProgress: return "in_progress";
    case MissionResult::kLanded: return "landed";
    case MissionResult::kWavedOff: return "waved_off";
    case MissionResult::kCrashed: return "crashed";
    case MissionResult::kDitched: return "ditched";
    case MissionResult::kTimedOut: return "timed_out";
  }
  return "?";
}

void MissionJudge::finish(MissionResult r, const char* why) noexcept {
  m_.result = r;
  m_.finished = true;
  set_reason(m_, why);
}

const MissionStatus& MissionJudge::step(const StepFacts& f, const contact::LandingMetrics& lm,
                                        const ship::MonitorOutput& mon, const Takeover& takeover) noexcept {
  MissionStatus& m = m_;
  m.taken_over = takeover.taken_over;
  m.takeover_time_s = takeover.time_s;
  m.takeover_axis = takeover.axis;
  if (m.finished) return m;
  m.t_s = f.t_s;
  m.landing = lm;
  if (f.heli_status != heli::Status::ok) {
    m.heli_status = f.heli_status;
    finish(MissionResult::kCrashed, heli::to_string(f.heli_status));
    return m;
  }
  if (f.ditching || f.down_m > 0.0) {
    finish(MissionResult::kDitched, "contact with the sea");
    return m;
  }
  if (lm.touched_down && m.deck_roll_at_td_deg == 0.0 && m.deck_pitch_at_td_deg == 0.0 &&
      m.rel_vertical_speed_at_td_mps == 0.0) {
    // First contact: the touchdown figures.
    m.deck_roll_at_td_deg = mon.roll_deg;
    m.deck_pitch_at_td_deg = mon.pitch_deg;
    m.deck_heave_rate_at_td_mps = mon.heave_rate_mps;
    double sink = 0.0, horiz = 0.0;
    for (std::size_t i = 0; i < lm.leg_count; ++i) {
      if (!lm.legs[i].touched) continue;
      sink = std::max(sink, lm.legs[i].sink_speed_mps);
      horiz = std::max(horiz, lm.legs[i].horizontal_speed_mps);
    }
    m.rel_vertical_speed_at_td_mps = sink > 0.0 ? sink : 1e-9;
    m.rel_horizontal_speed_at_td_mps = horiz;
    m.position_error_at_td_m = std::hypot(lm.x_from_spot_m, lm.y_from_spot_m);
    if (lm.surface == contact::SurfaceKind::kDeck && sink > kCrashSinkSpeed_mps) {
      finish(MissionResult::kCrashed, "hard landing: sink speed above 3 m/s");
      return m;
    }
  }
  if (lm.touched_down && lm.surface == contact::SurfaceKind::kDeck) {
    if (std::abs(lm.roll_rel_deck_rad) > kCrashAttitude_rad) {
      finish(MissionResult::kCrashed, "roll-over on the deck");
      return m;
    }
    if (!m.all_wheels_down && f.legs_on_deck >= f.legs_total && f.legs_total > 0) {
      m.all_wheels_down = true;
      m.all_down_time_s = f.t_s;
    }
    if (m.all_wheels_down) {
      m.time_on_deck_s = f.t_s - m.all_down_time_s;
      m.max_dist_from_spot_on_deck_m = std::max(m.max_dist_from_spot_on_deck_m, std::hypot(f.rel_x_m, f.rel_y_m));
      if (!lm.stayed_on_deck) {
        finish(MissionResult::kCrashed, "left the deck after touchdown");
        return m;
      }
      if (m.time_on_deck_s >= p_.on_deck_hold_s) {
        finish(MissionResult::kLanded, "landed and stayed on the deck");
        return m;
      }
    }
  }
  // The automatic pilot's wave-off counts only while it flies.
  if (!f.human_in_control && f.autopilot_waves_off && m.result != MissionResult::kWavedOff) {
    m.result = MissionResult::kWavedOff;
    m.t_s = f.t_s;
    set_reason(m, "no landing period: waved off");
  }
  if (m.result == MissionResult::kWavedOff && f.wheel_height_over_deck_m > kWaveOffDone_m) {
    m.finished = true;
    return m;
  }
  if (f.t_s >= p_.duration_s) {
    finish(m.result == MissionResult::kWavedOff ? MissionResult::kWavedOff : MissionResult::kTimedOut,
           "time-out before the mission ended");
  }
  return m;
}

}  // namespace hsim::mission
