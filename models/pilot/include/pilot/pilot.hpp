#pragma once
// The automatic pilot: guidance through the deck-landing mission task
// elements and a pilot model after the NASA pilot-vehicle loop structure
// (position -> velocity -> attitude -> cyclic; height -> climb rate ->
// collective; heading -> yaw rate -> pedal), the same structure the trim
// uses. It drives the same normalised inceptor channels a human would
// (cyclic x forward +, y right +, pedal right +, in [-1, 1]; collective up +
// in [0, 1]), so a human can take over at any time.
//
// Frame of the guidance: the ship frame at the landing spot, x along the ship's
// heading (towards the bow), y to starboard, z down. Heights are positive up.
#include <array>
#include <cstdint>
#include <limits>

namespace hsim::pilot {

enum class Approach : std::uint8_t { kStern, kPortQuarter };

enum class Phase : std::uint8_t {
  kApproach,       // closing on the hover point astern or on the port quarter
  kStationKeep,    // hover at the hover point, matching the ship's motion
  kTranslate,      // across (port quarter) or forward (stern) to over the spot
  kHoverOverSpot,  // station-keeping over the spot
  kWaitForPeriod,  // over the spot, waiting for a quiescent deck period
  kDescend,        // descent to touchdown
  kTouchdown,      // first contact until all wheels are down
  kOnDeck,         // collective down, holding
  kWaveOff,        // climb away (deck motion or limits exceeded)
  kCount
};

const char* to_string(Phase p) noexcept;

// What the pilot perceives, in the guidance frame.
struct Situation {
  std::array<double, 3> rel_position_m{};    // aircraft reference point - landing spot (x fwd, y stbd, z down)
  std::array<double, 3> rel_velocity_mps{};  // aircraft velocity relative to the deck, same axes
  double height_over_deck_m = 100.0;         // wheels above the (mean) deck surface (positive up)
  // The moving deck itself, for the last metres of the descent: wheel height
  // above it and the climb rate relative to it (NaN = not available, then the
  // mean-deck values are used throughout).
  double height_over_moving_deck_m = std::numeric_limits<double>::quiet_NaN();
  double climb_rel_moving_deck_mps = std::numeric_limits<double>::quiet_NaN();
  double roll_rad = 0.0, pitch_rad = 0.0;
  double heading_rad = 0.0;  // aircraft heading (world)
  double p_radps = 0.0, q_radps = 0.0, r_radps = 0.0;
  double ship_heading_rad = 0.0;
  double ship_speed_mps = 0.0;
  double airspeed_mps = 0.0;
  bool landing_period = false;  // from the deck-motion monitor
  int wheels_in_contact = 0;
  int wheels_total = 3;
};

struct Params {
  Approach approach = Approach::kPortQuarter;
  // Hover points (guidance frame, m): astern of the spot for the stern
  // approach; on the port side abeam of the spot for the port-quarter one.
  double stern_hover_x_m = -30.0;
  double port_hover_y_m = -25.0;
  double hover_height_m = 8.0;       // wheels above the deck at the hover points
  double over_spot_height_m = 4.0;   // wheels above the deck over the spot
  double approach_speed_mps = 20.0;  // closing speed relative to the ship, far out
  double approach_decel_mps2 = 0.6;  // comfortable deceleration to the hover point
  double translate_speed_mps = 1.5;
  double descent_rate_mps = 0.6;   // relative to the deck
  double flare_height_m = 2.0;     // below this over the moving deck, the sink rate is held relative to it
  double station_time_s = 4.0;     // settled time at each hover point before moving on
  double settle_position_m = 1.0;  // "settled": position error and
  double settle_speed_mps = 0.4;   //   speed relative to the deck below these
  double max_wait_s = 120.0;       // wave off if no landing period comes
  double max_bank_rad = 0.35;
  double max_pitch_rad = 0.30;
  // Loop gains (outer to inner). The two integrators were raised (k_vel_i
  // 0.03 -> 0.08, k_att_i 0.4 -> 1.2) for the ship's airwake: descending
  // over the spot into the hangar's recirculation the rotor loses its wind
  // within seconds, its trim changes (the flapping that speed gave it goes),
  // and the slower loops let the aircraft drift 2-3 m to starboard before
  // they found the new trim (tools/missions/mission-table: 20 of 40 within
  // 2 m; now 40 of 40). The attitude gain was raised (k_att 1.6 -> 2.4)
  // for the main rotor's wake on the tailplane: between about 18 and 24 kt
  // of air the wake sweeps over the tail and its download grows from 0 to
  // 16 m/s, a pitching moment that rises with speed (a strong M_u). With
  // the softer attitude loop the hover at those speeds became a growing
  // 7 s pitch-and-speed oscillation (0 to 9 deg of pitch, 20.5 to 23.5 kt,
  // in a steady 22 kt wind over the deck, no airwake) that never settled
  // over the spot. With 2.4 the attitude the velocity loop asks for is
  // the one flown: wind-over-deck map 37 of 40 with the tail wake, 37
  // without it (29 before); 2.0 gives 34, 3.2 gives 36.
  double k_pos = 0.25;      // 1/s: position error -> velocity command
  double k_vel = 0.35;      // 1/s: velocity error -> acceleration command
  double k_vel_i = 0.08;    // 1/s^2
  double k_att = 2.4;       // stick per rad of attitude error (was 1.6: above)
  double k_att_i = 1.2;     // stick per rad s: finds the stick trim of the present speed
  double k_rate = 0.55;     // stick per rad/s
  double k_h = 0.5;         // 1/s: height error -> climb rate command
  double k_climb = 0.12;    // collective per m/s of climb-rate error
  double k_climb_i = 0.04;  // collective per m of integrated climb-rate error
  double k_psi = 0.9;       // pedal per rad heading error
  double k_psi_rate = 0.6;  // pedal per rad/s yaw rate
  double k_psi_i = 0.1;
  double collective_down_rate = 0.25;  // per second after touchdown
};

// Trim values the pilot starts from (from hsim's trim): the stick positions
// and attitudes of the initial flight condition.
struct Trim {
  std::array<double, 4> stick{0.0, 0.0, 0.5, 0.0};
  double pitch_rad = 0.0;
  double roll_rad = 0.0;
};

struct Command {
  std::array<double, 4> stick{0.0, 0.0, 0.5, 0.0};
  Phase phase = Phase::kApproach;
  std::array<double, 3> target_position_m{};  // current guidance target (guidance frame)
};

struct State {
  Phase phase = Phase::kApproach;
  double phase_time_s = 0.0;
  double settled_time_s = 0.0;
  // Integrators, each holding its own contribution (so their limits are in
  // the units they act in): acceleration (m/s^2), stick, collective, pedal.
  std::array<double, 2> vel_int{};
  std::array<double, 2> att_int{};
  double climb_int = 0.0;
  double psi_int = 0.0;
  double collective = 0.5;
  double target_x_m = 0.0, target_y_m = 0.0, target_h_m = 0.0;  // moving guidance target
  std::array<double, 2> target_v{};                             // rate-limited velocity command
  bool started = false;
};

// One update of the pilot at its own period (the autopilot task). Pure.
Command step(const Params& p, const Trim& trim, State& st, const Situation& s, double dt_s) noexcept;

}  // namespace hsim::pilot
