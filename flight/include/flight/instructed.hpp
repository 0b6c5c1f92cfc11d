#pragma once
// What an instructor's commands put in force on a flight, as one component:
// the wind (a new one is flown into at kWindRate, never in a jump), the AFCS
// modes, the failures (engines, the SAS, the tail-rotor drive, a held
// inceptor axis) and the last command's number; the handshake that keeps a
// restarted flight on its new trim until the automatic pilot and the AFCS
// have restarted too; and where a restart places the aircraft.
#include <array>
#include <cstdint>

#include "common/frames.hpp"
#include "flight/commands.hpp"
#include "flight/messages.hpp"
#include "heli/model.hpp"
#include "mission/control_selection.hpp"
#include "ship/ship_model.hpp"

namespace hsim::flight {

// How fast an instructor's wind change is flown into: 1 m/s per second (about 2 kt/s).
inline constexpr double kWindRate_mps2 = 1.0;

class Instructed {
 public:
  explicit Instructed(const frames::Vec3& wind_ned_mps) noexcept : wind_(wind_ned_mps), wind_target_(wind_ned_mps) {}

  // A wind, AFCS or failure command (others are not this component's and
  // change nothing here). `stick_flown`: the cockpit's stick of the last step (a failed
  // axis holds it); `engine_count`: the aircraft's engines.
  void apply(const IosCommand& c, const mission::Stick& stick_flown, int engine_count) noexcept;
  void record(std::uint32_t seq) noexcept { seq_ = seq; }

  // The wind of this step: towards the instructor's at kWindRate.
  const frames::Vec3& step_wind(double dt_s) noexcept;
  const frames::Vec3& wind() const noexcept { return wind_; }
  // A failed inceptor axis stays where it was when it failed.
  void hold_failed_axes(mission::Stick& stick) const noexcept;

  const FailureState& failures() const noexcept { return failures_; }
  std::uint32_t afcs_modes() const noexcept { return afcs_modes_; }  // AfcsBits; 0: the scenario's
  std::uint32_t last_seq() const noexcept { return seq_; }

 private:
  frames::Vec3 wind_;
  frames::Vec3 wind_target_;
  FailureState failures_;
  std::array<double, 4> held_stick_{};  // the inceptor axes a failure holds
  std::uint32_t afcs_modes_ = 0;
  std::uint32_t seq_ = 0;
};

// After a restart, until the automatic pilot and the AFCS have published
// from their own restart: the new trim stick, no AFCS inputs.
class RestartHandshake {
 public:
  void begin(std::uint64_t pilot_seq, std::uint64_t afcs_seq) noexcept {
    active_ = true;
    pilot_seq_ = pilot_seq;
    afcs_seq_ = afcs_seq;
  }
  // The automatic pilot's output as the step flies it.
  void pilot(PilotOut& po, const mission::Stick& trim_stick) const noexcept {
    if (active_ && po.seq == pilot_seq_) po.stick = trim_stick;  // the pilot has not restarted yet
  }
  // The AFCS's, and the end of the handshake once both have restarted.
  void afcs(AfcsOut& ao, const PilotOut& po) noexcept {
    if (!active_) return;
    if (ao.seq == afcs_seq_)
      ao = AfcsOut{};  // the AFCS has not restarted yet
    else if (po.seq != pilot_seq_)
      active_ = false;
  }

 private:
  bool active_ = false;
  std::uint64_t pilot_seq_ = 0, afcs_seq_ = 0;
};

// The aircraft of a restart: `r`'s trimmed state placed relative to the
// calm-water ship's spot (the frame the automatic pilot flies in, and the
// start's at time zero), not the heaving deck's. `wheel_z_m`: the lowest
// wheel below the CG.
void place_restart(const Restart& r, const ship::ShipState& ship, const frames::Vec3& spot_ship_m, double wheel_z_m,
                   heli::State& s) noexcept;

}  // namespace hsim::flight
