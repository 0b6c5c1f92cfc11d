#pragma once
// The time history: one row of history.csv per `record_every_ticks`
// dynamics steps, pushed by the dynamics task into a ring and written by the
// recorder's thread (tasks/recorder.hpp).
//
// Its columns are one table, kHistoryColumns: name (the CSV header), unit,
// decimals, the value from the SimState, and what it is. The writer, the
// report's reader (HistoryName: a column name checked at compile time), the
// debrief page's column list and the report's history-columns.json (for
// tools) all come from it: adding a column is one row here and its test.
#include <array>
#include <cstdio>
#include <string_view>

#include "common/units.hpp"
#include "tasks/messages.hpp"
#include "tasks/recorder.hpp"

namespace hsim::tasks {

struct HistoryColumn {
  const char* name;  // the CSV header: unit in the name
  const char* unit;  // "-" for a ratio, a count or a code
  int decimals;      // printed with this many (0: an integer)
  double (*value)(const SimState&);
  const char* meaning;
};

inline constexpr std::array kHistoryColumns = std::to_array<HistoryColumn>({
    {"t_s", "s", 4, [](const SimState& s) -> double { return s.t_s; }, "simulated time at the end of the step"},
    {"north_m", "m", 3, [](const SimState& s) -> double { return s.pos_ned_m[0]; },
     "helicopter CG, north of the origin"},
    {"east_m", "m", 3, [](const SimState& s) -> double { return s.pos_ned_m[1]; }, "helicopter CG, east of the origin"},
    {"down_m", "m", 3, [](const SimState& s) -> double { return s.pos_ned_m[2]; }, "helicopter CG, below sea level"},
    {"rel_x_m", "m", 3, [](const SimState& s) -> double { return s.rel_pos_m[0]; },
     "from the landing spot, ship heading axes, to the bow"},
    {"rel_y_m", "m", 3, [](const SimState& s) -> double { return s.rel_pos_m[1]; },
     "from the landing spot, to starboard"},
    {"rel_z_m", "m", 3, [](const SimState& s) -> double { return s.rel_pos_m[2]; }, "from the landing spot, down"},
    {"rel_vx_mps", "m/s", 3, [](const SimState& s) -> double { return s.rel_vel_mps[0]; },
     "velocity relative to the deck, to the bow"},
    {"rel_vy_mps", "m/s", 3, [](const SimState& s) -> double { return s.rel_vel_mps[1]; },
     "velocity relative to the deck, to starboard"},
    {"rel_vz_mps", "m/s", 3, [](const SimState& s) -> double { return s.rel_vel_mps[2]; },
     "velocity relative to the deck, down"},
    {"wheel_height_m", "m", 3, [](const SimState& s) -> double { return s.wheel_height_over_deck_m; },
     "lowest wheel over the deck"},
    {"roll_deg", "deg", 3, [](const SimState& s) -> double { return s.roll_rad * units::kDegPerRad; }, "roll attitude"},
    {"pitch_deg", "deg", 3, [](const SimState& s) -> double { return s.pitch_rad * units::kDegPerRad; },
     "pitch attitude"},
    {"heading_deg", "deg", 3, [](const SimState& s) -> double { return s.heading_rad * units::kDegPerRad; },
     "heading, true"},
    {"p_degps", "deg/s", 3, [](const SimState& s) -> double { return s.omega_body_radps[0] * units::kDegPerRad; },
     "roll rate, body"},
    {"q_degps", "deg/s", 3, [](const SimState& s) -> double { return s.omega_body_radps[1] * units::kDegPerRad; },
     "pitch rate, body"},
    {"r_degps", "deg/s", 3, [](const SimState& s) -> double { return s.omega_body_radps[2] * units::kDegPerRad; },
     "yaw rate, body"},
    {"airspeed_kt", "kt", 2, [](const SimState& s) -> double { return units::mps_to_kt(s.airspeed_mps); },
     "true airspeed of the CG"},
    {"climb_mps", "m/s", 3, [](const SimState& s) -> double { return s.climb_rate_mps; }, "rate of climb"},
    {"ctl_lon", "-", 4, [](const SimState& s) -> double { return s.controls[0]; },
     "longitudinal cyclic flown, after the AFCS (fwd +, -1..1)"},
    {"ctl_lat", "-", 4, [](const SimState& s) -> double { return s.controls[1]; },
     "lateral cyclic flown, after the AFCS (right +)"},
    {"ctl_col", "-", 4, [](const SimState& s) -> double { return s.controls[2]; },
     "collective flown, after the AFCS (up +, 0..1)"},
    {"ctl_ped", "-", 4, [](const SimState& s) -> double { return s.controls[3]; },
     "pedals flown, after the AFCS (right +)"},
    {"pilot_lon", "-", 4, [](const SimState& s) -> double { return s.pilot_stick[0]; },
     "the cockpit's longitudinal cyclic (the pilot's or the automatic pilot's)"},
    {"pilot_lat", "-", 4, [](const SimState& s) -> double { return s.pilot_stick[1]; }, "the cockpit's lateral cyclic"},
    {"pilot_col", "-", 4, [](const SimState& s) -> double { return s.pilot_stick[2]; }, "the cockpit's collective"},
    {"pilot_ped", "-", 4, [](const SimState& s) -> double { return s.pilot_stick[3]; }, "the cockpit's pedals"},
    {"sas_lon", "-", 4, [](const SimState& s) -> double { return s.afcs_series[0]; },
     "AFCS series actuator, longitudinal"},
    {"sas_lat", "-", 4, [](const SimState& s) -> double { return s.afcs_series[1]; }, "AFCS series actuator, lateral"},
    {"sas_col", "-", 4, [](const SimState& s) -> double { return s.afcs_series[2]; },
     "AFCS series actuator, collective"},
    {"sas_ped", "-", 4, [](const SimState& s) -> double { return s.afcs_series[3]; }, "AFCS series actuator, pedals"},
    {"trim_lon", "-", 4, [](const SimState& s) -> double { return s.afcs_trim[0]; },
     "AFCS parallel trim, longitudinal"},
    {"trim_lat", "-", 4, [](const SimState& s) -> double { return s.afcs_trim[1]; }, "AFCS parallel trim, lateral"},
    {"trim_col", "-", 4, [](const SimState& s) -> double { return s.afcs_trim[2]; }, "AFCS parallel trim, collective"},
    {"trim_ped", "-", 4, [](const SimState& s) -> double { return s.afcs_trim[3]; }, "AFCS parallel trim, pedals"},
    {"theta0_deg", "deg", 3, [](const SimState& s) -> double { return s.blade_angles_rad[0] * units::kDegPerRad; },
     "main-rotor collective pitch at 0.75 R"},
    {"theta1c_deg", "deg", 3, [](const SimState& s) -> double { return s.blade_angles_rad[1] * units::kDegPerRad; },
     "main-rotor lateral cyclic pitch"},
    {"theta1s_deg", "deg", 3, [](const SimState& s) -> double { return s.blade_angles_rad[2] * units::kDegPerRad; },
     "main-rotor longitudinal cyclic pitch"},
    {"tail_deg", "deg", 3, [](const SimState& s) -> double { return s.blade_angles_rad[3] * units::kDegPerRad; },
     "tail-rotor collective pitch"},
    {"power_kW", "kW", 1, [](const SimState& s) -> double { return s.total_power_W / 1e3; },
     "shaft power, main and tail rotor"},
    {"torque_kNm", "kN m", 2, [](const SimState& s) -> double { return s.main_torque_Nm / 1e3; },
     "main-rotor aerodynamic torque"},
    {"rotor_radps", "rad/s", 3, [](const SimState& s) -> double { return s.rotor_speed_radps; }, "main-rotor speed"},
    {"ship_north_m", "m", 2, [](const SimState& s) -> double { return s.ship_pos_ned_m[0]; },
     "ship reference point, north"},
    {"ship_east_m", "m", 2, [](const SimState& s) -> double { return s.ship_pos_ned_m[1]; },
     "ship reference point, east"},
    {"ship_heading_deg", "deg", 2, [](const SimState& s) -> double { return s.ship_heading_rad * units::kDegPerRad; },
     "ship heading, true"},
    {"ship_speed_kt", "kt", 2, [](const SimState& s) -> double { return units::mps_to_kt(s.ship_speed_mps); },
     "ship speed over the ground"},
    {"ship_roll_deg", "deg", 3, [](const SimState& s) -> double { return s.ship_roll_rad * units::kDegPerRad; },
     "ship roll"},
    {"ship_pitch_deg", "deg", 3, [](const SimState& s) -> double { return s.ship_pitch_rad * units::kDegPerRad; },
     "ship pitch"},
    {"ship_heave_m", "m", 3, [](const SimState& s) -> double { return s.ship_heave_m; },
     "heave of the ship reference point (down +)"},
    {"deck_roll_deg", "deg", 3, [](const SimState& s) -> double { return s.deck_roll_deg; },
     "deck roll at the landing spot (deck monitor)"},
    {"deck_pitch_deg", "deg", 3, [](const SimState& s) -> double { return s.deck_pitch_deg; },
     "deck pitch at the landing spot"},
    {"deck_heave_rate_mps", "m/s", 3, [](const SimState& s) -> double { return s.deck_heave_rate_mps; },
     "heave rate of the landing spot"},
    {"deck_energy_index", "-", 3, [](const SimState& s) -> double { return s.deck_energy_index; },
     "the deck monitor's energy index"},
    {"deck_cue", "-", 0, [](const SimState& s) -> double { return static_cast<int>(s.deck_cue); },
     "landing-period cue: 0 red, 1 amber, 2 green"},
    {"legs_on_deck", "-", 0, [](const SimState& s) -> double { return s.legs_on_deck; },
     "landing-gear legs in contact"},
    {"pilot_phase", "-", 0, [](const SimState& s) -> double { return s.pilot_phase; },
     "the automatic pilot's phase (pilot::Phase)"},
    {"human_in_control", "-", 0, [](const SimState& s) -> double { return s.human_in_control ? 1 : 0; },
     "1: a human took over from the automatic pilot"},
    {"ios_seq", "-", 0, [](const SimState& s) -> double { return static_cast<unsigned>(s.ios_seq); },
     "the last instructor's command applied (0: none)"},
});
inline constexpr std::size_t kHistoryColumnCount = kHistoryColumns.size();

constexpr bool has_history_column(std::string_view name) {
  for (const HistoryColumn& c : kHistoryColumns) {
    if (name == c.name) return true;
  }
  return false;
}

// A column's name, checked against the table where it is written: a
// misspelt name does not compile.
struct HistoryName {
  consteval HistoryName(const char* n) : name(n) {  // NOLINT: implicit from a literal on purpose
    if (!has_history_column(n)) throw "not a column of tasks::kHistoryColumns";
  }
  const char* name;
};

struct HistoryRow {
  SimState s;
  static const char* csv_header();
  void write_csv(std::FILE* f) const;
};

using HistoryRecorder = Recorder<HistoryRow, 4096>;

}  // namespace hsim::tasks
