#pragma once
// The deck-motion monitor: roll, pitch and heave rate at the landing spot
// against limits, quiescent periods (intervals where all three stay within
// their limits for at least a minimum duration) and a landing-period cue.
//
// Energy index. For each monitored quantity x with a characteristic period
// T (omega = 2 pi / T), e_x = (x^2 + (x' / omega)^2) / limit_x^2: the energy
// of an oscillator at that frequency normalised by the energy of one that
// just reaches the limit (for a sinusoid at omega it is the squared
// amplitude ratio, so it does not dip at zero crossings the way |x| does).
// The index is the largest of the three (roll, pitch, heave rate with heave
// acceleration as its derivative). Cue: green when within limits and index
// < green_index, red when out of limits or index >= 1, amber otherwise.
// Same spirit as the Landing Period Designator's energy index (Ferrier,
// Bradley & Manning); the form here is hsim's own and is the one documented.
#include <cstdint>

#include "common/kinematics.hpp"
#include "common/param_error.hpp"

namespace hsim::ship {

struct MonitorParams {
  double roll_limit_deg = 3.0;  // seed paper: landing discouraged above 3 deg roll or pitch
  double pitch_limit_deg = 3.0;
  double heave_rate_limit_mps = 2.0;  // navy design limit for deck vertical velocity (see README)
  double min_quiescent_s = 10.0;
  double roll_period_s = 11.0;  // characteristic periods for the energy index
  double pitch_period_s = 7.0;
  double heave_period_s = 7.0;
  double green_index = 0.5;
  common::Validation validate() const;
};

enum class LandingCue : std::uint8_t { kRed = 0, kAmber = 1, kGreen = 2 };

struct QuiescentPeriod {
  double start_s = 0.0;
  double duration_s = 0.0;
};

struct MonitorOutput {
  double t_s = 0.0;  // time of the sample just processed
  double roll_deg = 0.0;
  double pitch_deg = 0.0;
  double heave_rate_mps = 0.0;  // landing spot, up positive
  bool within_limits = false;
  double quiet_for_s = 0.0;          // length of the current within-limits run
  bool in_quiescent_period = false;  // current run already >= min_quiescent_s
  double energy_index = 0.0;
  LandingCue cue = LandingCue::kRed;
  bool period_closed = false;  // a quiescent period ended with this sample
  QuiescentPeriod closed{};    // ... this one
  std::uint64_t periods_found = 0;
  double time_within_s = 0.0;  // total time within limits so far
  double time_total_s = 0.0;
};

class DeckMonitor {
 public:
  explicit DeckMonitor(const MonitorParams& p, double t0_s = 0.0) noexcept : p_(p), t_(t0_s) {}
  // One sample, representing [t, t + dt) where t is the monitor's clock
  // (t0 + sum of previous dt). Allocation-free.
  const MonitorOutput& update(const common::DeckState& deck, double dt_s) noexcept;
  // Closes a run that is still open at the end of a record (reported if long enough).
  const MonitorOutput& finish() noexcept;
  const MonitorOutput& output() const noexcept { return out_; }
  const MonitorParams& params() const noexcept { return p_; }

 private:
  MonitorParams p_;
  double t_;
  bool run_open_ = false;
  double run_start_s_ = 0.0;
  double run_len_s_ = 0.0;
  MonitorOutput out_{};
};

}  // namespace hsim::ship
