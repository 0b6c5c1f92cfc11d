#pragma once
// What an instructor's station asks of a flight: the commands (IosCommand, a
// type per command),
// the failures they put in force (FailureState), the AFCS modes, and a
// prepared reset or reposition (Restart). Plain, trivially copyable types:
// they cross from the IOS's threads to the dynamics task through rings and
// channels (tasks/instructor.hpp).
#include <array>
#include <cstdint>
#include <type_traits>
#include <variant>

#include "afcs/afcs.hpp"
#include "heli/rotor_state.hpp"
#include "pilot/pilot.hpp"

namespace hsim::flight {

// The kinds of command, in the order of IosPayload's alternatives (its index).
enum class IosCommandKind : std::uint8_t { kFreeze, kRun, kWind, kRestart, kShip, kAutopilot, kAfcs, kFailure, kSea };
const char* to_string(IosCommandKind k) noexcept;

// The AFCS modes as bits (kAfcs); bit 7 says "the IOS sets the modes".
enum AfcsBits : std::uint32_t {
  kAfcsSas = 1U << 0,
  kAfcsAttitude = 1U << 1,
  kAfcsAltitude = 1U << 2,
  kAfcsRadarAltitude = 1U << 3,
  kAfcsHeading = 1U << 4,
  kAfcsAirspeed = 1U << 5,
  kAfcsSetByIos = 1U << 7,
};
// Each mode's bit, its name (as the IOS's page, its commands and the event
// log say it) and its flag in afcs::ModeRequest.
struct AfcsModeName {
  std::uint32_t bit;
  const char* name;
  bool afcs::ModeRequest::*mode;
};
inline constexpr std::array<AfcsModeName, 6> kAfcsModeNames{
    {{kAfcsSas, "sas", &afcs::ModeRequest::sas},
     {kAfcsAttitude, "attitude", &afcs::ModeRequest::attitude_hold},
     {kAfcsAltitude, "altitude", &afcs::ModeRequest::altitude_hold},
     {kAfcsRadarAltitude, "radar_altitude", &afcs::ModeRequest::altitude_radar},
     {kAfcsHeading, "heading", &afcs::ModeRequest::heading_hold},
     {kAfcsAirspeed, "airspeed", &afcs::ModeRequest::airspeed_hold}}};

enum class Failure : std::uint8_t {
  kEngine,          // one engine (cmd::Fail::index 1..count): no torque, it runs down
  kAllEngines,      // every engine: the rotor speed decays unless the collective goes down (autorotation)
  kSas,             // the AFCS computer fails: no SAS, no holds, whatever the modes say
  kTailRotorDrive,  // the tail-rotor drive shaft: no tail-rotor thrust or torque
  kInceptor,        // an inceptor axis (index 0 cyclic fwd, 1 cyclic right, 2 collective, 3 pedals) holds where it was
  kCount,
};
const char* to_string(Failure f) noexcept;

// The failures in force (the dynamics task's; SimState and SelectionOut carry them).
struct FailureState {
  std::uint32_t engines = 0;  // bit i: engine i+1 failed
  bool sas = false;
  bool tail_rotor_drive = false;
  std::uint8_t inceptor_axes = 0;  // bit a: axis a held
  bool any() const noexcept { return engines != 0 || sas || tail_rotor_drive || inceptor_axes != 0; }
};

// One type per command, each with its own fields (named, with units).
namespace cmd {
struct Freeze {};
struct Run {};
struct Wind {
  double from_deg = 0.0;  // where the wind blows from, deg true
  double speed_kt = 0.0;
};
// A reset or a reposition: the aircraft at the start prepared in
// InstructorLink::restart under the command's seq.
struct Restart {};
struct Ship {  // the ship's own autopilot steers to them
  double speed_kt = 0.0;
  double heading_deg = 0.0;  // true
};
struct Autopilot {
  bool engaged = false;  // true: the automatic pilot flies; false: it drops out (the cockpit's inceptors fly)
};
struct Afcs {
  std::uint32_t modes = 0;  // AfcsBits: what the AFCS computer engages
};
struct Fail {
  Failure which = Failure::kEngine;
  bool active = true;  // false: cleared
  int index = 0;       // kEngine: the engine (1..count); kInceptor: the axis (0..3); else unused
};
// A new sea: the components prepared in InstructorLink::sea under the command's seq.
struct Sea {
  double hs_m = 0.0;        // significant wave height
  double tp_s = 0.0;        // peak period
  double toward_deg = 0.0;  // the direction the waves travel toward, deg true (NaN: as now, until the IOS fills it in)
  double fade_s = 0.0;      // the cross-fade
};
}  // namespace cmd

// In IosCommandKind's order.
using IosPayload = std::variant<cmd::Freeze, cmd::Run, cmd::Wind, cmd::Restart, cmd::Ship, cmd::Autopilot, cmd::Afcs,
                                cmd::Fail, cmd::Sea>;

struct IosCommand {
  std::uint32_t seq = 0;  // the IOS's number, from 1
  IosPayload what;
  IosCommandKind kind() const noexcept { return static_cast<IosCommandKind>(what.index()); }
};
static_assert(std::is_trivially_copyable_v<IosCommand>, "it crosses threads through rt::Ring");
static_assert(std::variant_size_v<IosPayload> == static_cast<std::size_t>(IosCommandKind::kSea) + 1);
static_assert(
    std::is_same_v<std::variant_alternative_t<static_cast<std::size_t>(IosCommandKind::kSea), IosPayload>, cmd::Sea>);
static_assert(std::is_same_v<std::variant_alternative_t<static_cast<std::size_t>(IosCommandKind::kFailure), IosPayload>,
                             cmd::Fail>);

// A command as the dynamics task applied it.
struct IosApplied {
  IosCommand command;
  double t_s = 0.0;                  // simulated time when applied
  std::uint64_t tick = 0;            // executive tick when applied
  std::uint64_t effective_tick = 0;  // executive tick from which it acts (a freeze's, a run's or a restart's boundary)
  bool changed = true;               // false: nothing to do (a freeze while frozen)
};

// A reset or a reposition, prepared off the periodic path (the trim is
// computed by the IOS's thread) and applied by every model task at the
// restart's boundary (SimClock::plan_restart).
struct Restart {
  std::uint32_t seq = 0;  // the command that carries it
  // The trimmed state (plain arrays: the channel copies bytes); its position
  // is placed relative to the deck when applied.
  std::array<double, 3> velocity_ned_mps{};
  std::array<double, 4> q_world_body{1.0, 0.0, 0.0, 0.0};  // w, x, y, z
  std::array<double, 3> omega_body_radps{};
  heli::RotorState rotor;
  pilot::Trim trim;                     // the automatic pilot's and the AFCS's new trim
  double rel_x_m = 0.0, rel_y_m = 0.0;  // from the landing spot, ship axes (x forward, y starboard)
  double height_m = 0.0;                // of the lowest wheel over the deck
};
static_assert(std::is_trivially_copyable_v<Restart>);

}  // namespace hsim::flight
