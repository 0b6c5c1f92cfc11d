#include "mission/control_selection.hpp"

#include <algorithm>
#include <cmath>

namespace hsim::mission {

Selection ControlSelector::step(double t_s, const Stick& autopilot_stick, const CockpitInput* cockpit) noexcept {
  Selection out;
  out.stick = autopilot_stick;
  if (cockpit != nullptr) {
    const CockpitInput& in = *cockpit;
    if (p_.autopilot && !takeover_.taken_over) watch_for_takeover(t_s, autopilot_stick, in);
    if (takeover_.taken_over) {
      const double fade =
          p_.takeover_fade_s > 0.0 ? std::max(0.0, 1.0 - (t_s - takeover_.time_s) / p_.takeover_fade_s) : 0.0;
      for (std::size_t a = 0; a < kAxes; ++a) {
        const AxisInput& ax = in.axes[a];
        if (ax.human && ax.state != AxisState::kNoSource && ax.state != AxisState::kWaiting) flown_[a] = ax.value;
        out.stick[a] = flown_[a] + fade * takeover_offset_[a];
      }
      out.from_inceptors = true;
    } else if (!p_.autopilot) {
      for (std::size_t a = 0; a < kAxes; ++a) {
        const AxisState st = in.axes[a].state;
        if (st == AxisState::kValid || st == AxisState::kStale || st == AxisState::kFailed) flown_[a] = in.axes[a].value;
      }
      out.stick = flown_;
      out.from_inceptors = true;
    }
  }
  out.human_in_control = human_in_control();
  return out;
}

void ControlSelector::watch_for_takeover(double t_s, const Stick& autopilot_stick, const CockpitInput& in) noexcept {
  if (p_.takeover_threshold <= 0.0) return;
  int trigger = -2;
  for (std::size_t a = 0; a < kAxes; ++a) {
    const AxisInput& ax = in.axes[a];
    if (ax.state != AxisState::kValid || !ax.human) continue;
    if (!rest_seen_[a]) {
      rest_seen_[a] = true;
      rest_[a] = ax.value;
      continue;
    }
    if (std::abs(ax.value - rest_[a]) > p_.takeover_threshold * p_.travel[a]) {
      trigger = static_cast<int>(a);
      break;
    }
  }
  if (trigger == -2 && in.afcs_disengage) trigger = -1;
  if (trigger == -2) return;
  takeover_ = {true, t_s, trigger};
  // Axes the human does not drive stay where the automatic pilot left them.
  for (std::size_t a = 0; a < kAxes; ++a) {
    const AxisInput& ax = in.axes[a];
    const bool human_axis = ax.human && (ax.state == AxisState::kValid || ax.state == AxisState::kStale);
    flown_[a] = human_axis ? ax.value : autopilot_stick[a];
    takeover_offset_[a] = autopilot_stick[a] - flown_[a];
  }
}

}  // namespace hsim::mission
