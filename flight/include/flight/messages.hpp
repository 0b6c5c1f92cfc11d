#pragma once
// What one flight step reads and writes, as the channels carry them (plain,
// trivially copyable, with the sequence numbers and timestamps of the data
// they were computed from): the automatic pilot's stick (PilotOut), the
// control selection's output (SelectionOut), the AFCS computer's commands
// (AfcsOut) and the state of the whole simulation (SimState). Who publishes
// each and who reads it: tasks/data_path.hpp.
#include <array>
#include <cmath>
#include <cstdint>
#include <type_traits>

#include "flight/commands.hpp"
#include "mission/judge.hpp"
#include "ship/deck_monitor.hpp"

namespace hsim::flight {

// The opposite direction of one in [0, 360) deg: where waves (or wind) come
// from for the direction they travel toward, and back.
inline double reciprocal_deg(double deg) noexcept { return std::fmod(deg + 180.0, 360.0); }

// A sea as SimState reports it.
struct SeaSummary {
  double hs_m = 0.0;        // significant wave height
  double tp_s = 0.0;        // peak period
  double toward_deg = 0.0;  // mean direction the waves travel toward, deg true
  std::uint64_t seed = 0;   // of its realisation (ship::SeaParams::seed)
  double from_deg() const noexcept { return reciprocal_deg(toward_deg); }
};

// The state the dynamics task publishes every tick.
struct SimState {
  std::uint64_t tick = 0;
  double t_s = 0.0;
  std::int64_t t_publish_ns = 0;          // CLOCK_MONOTONIC when published (0 on the virtual clock)
  std::uint64_t inceptor_seq = 0;         // sequence number of the inceptor/pilot sample used
  std::int64_t inceptor_read_ns = 0;      // when this step read it
  std::uint64_t inceptor_first_tick = 0;  // tick of the first step that read that sample
  std::int64_t inceptor_rx_ns =
      0;  // kernel receive time of that sample's newest input (= read for the automatic pilot)
  std::int64_t step_end_ns = 0;
  std::int64_t step_cpu_ns = 0;  // CPU time of the step from the read to its end (0 = not measured)
  // Helicopter (world NED, body FRD).
  std::array<double, 3> pos_ned_m{};
  std::array<double, 3> vel_ned_mps{};
  std::array<double, 4> q_wb{1.0, 0.0, 0.0, 0.0};  // w, x, y, z
  std::array<double, 3> omega_body_radps{};
  double roll_rad = 0.0, pitch_rad = 0.0, heading_rad = 0.0;
  double airspeed_mps = 0.0;
  double climb_rate_mps = 0.0;
  double rotor_azimuth_rad = 0.0;
  double rotor_speed_radps = 0.0;
  std::array<double, 8> flap_rad{};
  int blade_count = 0;
  double main_torque_Nm = 0.0;
  double total_power_W = 0.0;
  double thrust_N = 0.0;
  std::array<double, 3> specific_force_body_mps2{};
  std::array<double, 3> accel_body_mps2{};
  std::array<double, 3> alpha_body_radps2{};
  // The control system (SimSetup::control_system; zero without one): this
  // step's actuators at their rate limit or a stop (bit i: main-rotor
  // actuator i, bit 3: the tail rotor's), and the steps each was
  // rate-limited since the start (or the last restart); the AFCS's series
  // actuators' steps at their authority.
  std::uint8_t actuators_rate_limited = 0, actuators_at_stop = 0;
  std::array<std::uint64_t, 4> actuator_rate_limited_steps{};
  std::array<std::uint32_t, 4> afcs_series_saturated_steps{};
  // Controls: effective normalised positions (after AFCS) and the pilot's.
  std::array<double, 4> controls{};
  std::array<double, 4> pilot_stick{};
  std::array<double, 4> afcs_series{};
  std::array<double, 4> afcs_trim{};
  std::array<double, 4> blade_angles_rad{};  // theta0, theta1c, theta1s, tail
  // Ship and deck.
  std::array<double, 3> ship_pos_ned_m{};
  double ship_heading_rad = 0.0, ship_speed_mps = 0.0;
  double ship_roll_rad = 0.0, ship_pitch_rad = 0.0, ship_heave_m = 0.0;
  std::array<double, 3> spot_pos_ned_m{};
  std::array<double, 3> spot_vel_ned_mps{};
  std::array<double, 4> q_deck{1.0, 0.0, 0.0, 0.0};
  double deck_roll_deg = 0.0, deck_pitch_deg = 0.0, deck_heave_rate_mps = 0.0;
  double deck_energy_index = 0.0;
  ship::LandingCue deck_cue = ship::LandingCue::kRed;  // the deck monitor's landing-period cue
  // Relative to the landing spot (ship heading axes: x to the bow, y to starboard, z down).
  std::array<double, 3> rel_pos_m{};
  std::array<double, 3> rel_vel_mps{};
  double wheel_height_over_deck_m = 0.0;
  // Relative to the landing spot of the ship's calm-water (low-frequency)
  // pose: what a pilot station-keeps on, without chasing the deck's
  // wave-frequency motion. Same axes.
  std::array<double, 3> mean_rel_pos_m{};
  std::array<double, 3> mean_rel_vel_mps{};
  double wheel_height_over_mean_deck_m = 0.0;
  double radar_height_m = 0.0;
  // Contact.
  int legs_on_deck = 0;
  int legs_total = 0;
  bool ditching = false;
  std::array<double, 3> contact_force_body_N{};
  // Mission.
  int pilot_phase = 0;
  int heli_status = 0;
  bool human_in_control = false;  // a human took over from the automatic pilot
  // The air and the instructor.
  std::array<double, 3> wind_ned_mps{};  // the wind the step flew in (an IOS's change ramps in)
  std::uint32_t ios_seq = 0;             // the last IOS command applied (0: none)
  bool autopilot_engaged = false;        // the automatic pilot's stick flies (not dropped, not taken over)
  FailureState failures;                 // an instructor's failures in force
  std::uint32_t afcs_modes = 0;          // the IOS's AFCS modes (AfcsBits; 0: the scenario's)
  // The sea the ship is in; during an IOS's change (progress >= 0), the one
  // fading out, the incoming one and how far the fade is (0..1).
  SeaSummary sea;
  SeaSummary sea_incoming;
  double sea_change_progress = -1.0;
};
static_assert(std::is_trivially_copyable_v<SimState>);

// What the automatic pilot commands.
struct PilotOut {
  std::uint64_t seq = 0;
  std::int64_t t_sample_ns = 0;  // the pilot task's release
  std::array<double, 4> stick{0.0, 0.0, 0.5, 0.0};
  int phase = 0;
  std::array<double, 3> target_m{};
};
static_assert(std::is_trivially_copyable_v<PilotOut>);

// The control selection of the dynamics step (mission::ControlSelector):
// the stick the step flew and, while a human flies, the cockpit's trim
// buttons and fail-safe, for the AFCS and the control loader.
struct SelectionOut {
  std::uint64_t tick = 0;                           // of the dynamics step
  std::array<double, 4> stick{0.0, 0.0, 0.5, 0.0};  // normalised, before the AFCS
  bool human_in_control = false;                    // the automatic pilot is off or was taken over
  bool trim_release = false;                        // cyclic force-trim release held
  std::array<std::int8_t, 2> beep{};                // 4-way beep trim: fwd(+)/aft, right(+)/left
  bool hold_attitude = false;                       // inceptor fail-safe "hold_attitude" is active
  std::uint32_t afcs_modes = 0;  // the IOS's AFCS modes (AfcsBits, with kAfcsSetByIos); 0: the scenario's
  bool afcs_failed = false;      // an instructor's SAS failure: the AFCS computer gives nothing
};
static_assert(std::is_trivially_copyable_v<SelectionOut>);

// What the AFCS computer commands (SAS task).
struct AfcsOut {
  std::uint64_t seq = 0;
  std::array<double, 4> trim{0.0, 0.0, 0.0, 0.0};
  std::array<double, 4> series{0.0, 0.0, 0.0, 0.0};
  bool sas = false, attitude = false, altitude = false, heading = false, airspeed = false;
  std::array<std::uint32_t, 4> series_saturated_steps{};  // steps each series actuator spent at its authority
};
static_assert(std::is_trivially_copyable_v<AfcsOut>);

using mission::MissionResult;
using mission::MissionStatus;

}  // namespace hsim::flight
