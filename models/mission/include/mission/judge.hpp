#pragma once
// The mission judge: from what each dynamics step did, whether the mission
// is still in progress, or landed, waved off, crashed, ditched or timed out,
// with the touchdown figures. Called once per step, after the step.
//
//   crashed   the flight model failed; a touchdown on the deck sinking faster
//             than 3 m/s; rolled over on the deck (more than 0.35 rad
//             relative to it); left the deck after all wheels were down
//   ditched   contact with the sea, or the aircraft reference below sea level
//   landed    all wheels down and stayed on the deck for `on_deck_hold_s`
//   waved off the automatic pilot (while it flies) waved off; finished once
//             25 m above the deck
//   timed out `duration_s` reached first
#include <cstdint>
#include <type_traits>

#include "contact/contact_model.hpp"
#include "contact/landing_metrics.hpp"
#include "heli/model.hpp"
#include "mission/control_selection.hpp"
#include "ship/deck_monitor.hpp"

namespace hsim::mission {

enum class MissionResult : std::uint8_t { kInProgress, kLanded, kWavedOff, kCrashed, kDitched, kTimedOut };
const char* to_string(MissionResult r) noexcept;

struct MissionStatus {
  MissionResult result = MissionResult::kInProgress;
  bool finished = false;  // the run can stop
  double t_s = 0.0;
  contact::LandingMetrics landing{};
  bool all_wheels_down = false;
  double all_down_time_s = 0.0;
  double time_on_deck_s = 0.0;
  double deck_roll_at_td_deg = 0.0, deck_pitch_at_td_deg = 0.0, deck_heave_rate_at_td_mps = 0.0;
  double rel_vertical_speed_at_td_mps = 0.0, rel_horizontal_speed_at_td_mps = 0.0;
  double position_error_at_td_m = 0.0;
  double max_dist_from_spot_on_deck_m = 0.0;
  // Takeover by a human (ControlSelector): when and by what (the axis index,
  // or -1 for the AFCS-disengage button).
  bool taken_over = false;
  double takeover_time_s = 0.0;
  int takeover_axis = -1;
  char reason[96] = {};
  heli::Status heli_status = heli::Status::ok;
};
static_assert(std::is_trivially_copyable_v<MissionStatus>);

struct JudgeParams {
  double on_deck_hold_s = 5.0;  // all wheels down this long: landed
  double duration_s = 120.0;    // time-out
};

// What one step did, as the judge needs it.
struct StepFacts {
  double t_s = 0.0;  // the end of the step
  heli::Status heli_status = heli::Status::ok;
  bool ditching = false;  // the contact model's verdict
  double down_m = 0.0;    // the aircraft reference point's depth (NED z)
  int legs_on_deck = 0, legs_total = 0;
  double wheel_height_over_deck_m = 0.0;
  double rel_x_m = 0.0, rel_y_m = 0.0;  // from the landing spot (ship heading axes)
  bool autopilot_waves_off = false;     // the automatic pilot's phase is the wave-off
  bool human_in_control = false;
};

class MissionJudge {
 public:
  explicit MissionJudge(const JudgeParams& p) noexcept : p_(p) {}

  // `landing` from the contact::LandingTracker, `deck` from the deck monitor
  // of this step, `takeover` from the control selection.
  const MissionStatus& step(const StepFacts& f, const contact::LandingMetrics& landing, const ship::MonitorOutput& deck,
                            const Takeover& takeover) noexcept;
  const MissionStatus& status() const noexcept { return m_; }

 private:
  void finish(MissionResult r, const char* why) noexcept;

  JudgeParams p_;
  MissionStatus m_{};
};

}  // namespace hsim::mission
