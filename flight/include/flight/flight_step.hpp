#pragma once
// One dynamics tick of the simulation, without the executive: a pure
// component with named stages run in a stated order, as JSBSim's executive
// runs its models. The dynamics task (tasks/dynamics_task.hpp) subscribes,
// calls it, and publishes; a test calls it directly.
//
//   select_controls(tick, dt, pilot, cockpit) 1. inputs: the automatic pilot's
//                                              stick, the cockpit's sample
//                                           2. control selection: which stick
//                                              flies, the takeover and its fade,
//                                              a failed axis held, the
//                                              inceptors' transport delay
//                                              -> SelectionOut (the `selection` channel)
//   advance(afcs)                           3. control path: AFCS mix, rigging,
//                                              the control system's actuators
//                                           4. environment: the ship and its
//                                              deck, the surface below the hub,
//                                              the wind (an instructor's ramps
//                                              in), the ship's airwake
//                                           5. contact: deck or sea, landing
//                                              metrics, the deck monitor
//                                           6. helicopter: the model's step
//                                           7. state: SimState
//                                           8. judge: the mission's status
//
// An instructor's commands (command()) and a restart (restart()) act between
// ticks; what they set in force is the Instructed component
// (flight/instructed.hpp).
#include <array>
#include <cstdint>
#include <optional>
#include <span>

#include "airwake/ship_airwake.hpp"
#include "contact/contact_model.hpp"
#include "contact/landing_metrics.hpp"
#include "control_system/control_system.hpp"
#include "flight/instructed.hpp"
#include "flight/messages.hpp"
#include "flight/test_hooks.hpp"
#include "heli/model.hpp"
#include "mission/control_selection.hpp"
#include "mission/judge.hpp"
#include "mission/ship_relative.hpp"
#include "pilot/pilot.hpp"
#include "ship/deck_monitor.hpp"
#include "ship/ship_model.hpp"

namespace hsim::flight {

// What a flight is flown with; the referenced parameters outlive the step.
struct FlightParams {
  FlightParams(const heli::Params& aircraft_params, const ship::Params& ship_params, const afcs::Params& afcs_params,
               std::span<const contact::LegParams> landing_gear) noexcept
      : aircraft(aircraft_params), ship(ship_params), afcs(afcs_params), gear(landing_gear) {}
  const heli::Params& aircraft;
  const ship::Params& ship;
  const afcs::Params& afcs;
  std::span<const contact::LegParams> gear;
  const control_system::ControlSystemParams* control_system = nullptr;  // null: the rigging's angles go to the rotor
  mission::SelectionParams selection;
  mission::JudgeParams judge;
  double wind_from_deg = 0.0, wind_speed_kt = 0.0;  // the scenario's wind at the start
  double dt_s = 0.0026;
  double nan_at_s = -1.0;  // a test build's "nan@T" fault (< 0: none)
};

// The models the step advances; they outlive it.
struct FlightModels {
  const heli::Model& heli;
  const contact::ContactModel& contact;
  ship::ShipModel& ship;
  // The ship's airwake, updated with the ship and the wind every step and
  // read by the helicopter at each of its parts; null: the uniform wind.
  airwake::ShipAirwake* airwake = nullptr;
};

// The cockpit's inceptors as the control selection reads them (the task
// turns the rig's sample into this).
struct CockpitSample {
  mission::CockpitInput input;
  std::uint64_t seq = 0;              // the sample's sequence number
  bool buttons_valid = false;         // the buttons below are meaningful
  bool trim_release = false;          // cyclic force-trim release held
  std::array<std::int8_t, 2> beep{};  // 4-way beep trim: fwd(+)/aft, right(+)/left
  bool hold_attitude = false;         // the inceptor fail-safe "hold_attitude" is active
};

class FlightStep {
 public:
  FlightStep(const FlightParams& params, FlightModels models, const heli::State& start, const pilot::Trim& trim);
  FlightStep(FlightParams&&, FlightModels, const heli::State&, const pilot::Trim&) = delete;

  // Stages 1 and 2, at simulated tick `tick` of `dt_s` (the executive's
  // tick). `cockpit`: null without inceptors. The result is what the
  // `selection` channel carries.
  SelectionOut select_controls(std::uint64_t tick, double dt_s, const PilotOut& pilot,
                               const CockpitSample* cockpit) noexcept;
  // Whether the cockpit's sample (not the automatic pilot's) flies this step
  // (after select_controls).
  bool flown_from_cockpit() const noexcept { return selection_.from_inceptors; }

  // Stages 3 to 8, after select_controls of the same tick. The state's
  // timestamps (read, receive, step end, CPU, publish) are the caller's to
  // fill in before it publishes the state.
  struct Result {
    SimState state;
    const MissionStatus* mission = nullptr;  // the judge's, valid until the next advance
    bool sea_change_over = false;            // an instructor's sea has faded in on this step
  };
  Result& advance(const AfcsOut& afcs) noexcept;

  // An instructor's command, at the start of a tick (before select_controls).
  // Freeze, run and restart are the clock's (the caller plans them); the
  // flight only records their number. `pilot_stick`: the automatic pilot's
  // newest stick; `sea`: the components offered with a kSea command (null:
  // none). Returns whether it changed anything.
  bool command(const IosCommand& c, double t_s, const mission::Stick& pilot_stick, ship::SeaComponents* sea) noexcept;

  // An instructor's reset or reposition at its boundary: the aircraft placed
  // relative to the deck where it is now, contact, landing and mission anew.
  // `pilot_seq`, `afcs_seq`: the newest automatic pilot's and AFCS's outputs
  // then, which were made before their own restart (the step flies the new
  // trim, without AFCS inputs, until both have published again).
  void restart(const Restart& r, std::uint64_t pilot_seq, std::uint64_t afcs_seq) noexcept;
  // While frozen after a restart: `s` (the newest state) with the aircraft
  // where it now is (the models do not move).
  void frozen_state(SimState& s) const noexcept;

  // The trim the automatic pilot and the AFCS fly from (the start's, or the last restart's).
  const pilot::Trim& trim() const noexcept { return trim_; }
  // Quiescent periods the deck monitor closed so far.
  std::span<const ship::QuiescentPeriod> quiescent_periods() const noexcept { return {periods_.data(), period_count_}; }

 private:
  // The stages of advance(), in order.
  heli::Inputs control_path(const AfcsOut& afcs, std::array<double, 4>& mixed) noexcept;
  struct Environment {
    common::DeckState deck;
    mission::SurfaceBelow below;
  };
  Environment environment(heli::Inputs& in) noexcept;
  contact::ContactResult contact(const common::DeckState& deck, double t_s, heli::Inputs& in,
                                 const ship::MonitorOutput*& mon) noexcept;
  void assemble(SimState& s, const heli::Outputs& out, const common::DeckState& deck, const ship::MonitorOutput& mon,
                const contact::ContactResult& cr) const noexcept;
  void put_kinematics(SimState& s, const common::DeckState& deck) const noexcept;
  const MissionStatus& judge(const SimState& s, heli::Status status, const contact::ContactResult& cr,
                             const ship::MonitorOutput& mon) noexcept;

  const FlightParams& p_;
  FlightModels models_;
  pilot::Trim trim_;
  heli::State heli_state_;
  contact::ContactState contact_state_;
  contact::LandingTracker tracker_;
  ship::DeckMonitor monitor_;
  mission::ControlSelector selector_;
  mission::MissionJudge judge_;
  Instructed instructed_;
  RestartHandshake handshake_;
  double wheel_z_m_ = 0.0;  // the lowest wheel below the CG (body z)
  std::array<frames::Vec3, contact::kMaxLegs> wheels_body_m_{};
  std::size_t wheel_count_ = 0;
  // The control system, if the aircraft has one; put at rest where the
  // first step after the start or a restart asks (no transient from trim).
  std::optional<control_system::ControlSystem> control_system_;
  bool control_system_at_rest_ = false;
  // This tick's, between select_controls and advance.
  std::uint64_t tick_ = 0;
  double dt_s_ = 0.0;
  double t_s_ = 0.0;
  PilotOut pilot_;
  mission::Selection selection_;
  std::array<double, 4> last_stick_{};                // the stick the cockpit flew (what history calls the pilot's)
  std::uint64_t seen_seq_ = 0;                        // sample (or pilot command) the previous step read
  std::uint64_t first_tick_ = 0;                      // and the tick of its first read
  bool sea_taken_ = false;                            // an instructor's sea is in the ship until its change is over
  std::array<ship::QuiescentPeriod, 512> periods_{};  // filled on the periodic path: fixed storage
  std::size_t period_count_ = 0;
  Result result_;
};

}  // namespace hsim::flight
