#pragma once
// Automatic flight control system: stability augmentation (rate damping and
// attitude retention through limited-authority series actuators) and the
// autopilot holds (attitude, barometric/radar altitude, heading, airspeed)
// through rate-limited parallel trim actuators.
//
// Units: every control quantity is in normalised inceptor units, the same as
// the pilot's: cyclic x (forward +) and y (right +) and pedals (right +) in
// [-1, 1], collective (up +) in [0, 1]. The primary flight control input
// manager (tasks/) adds pilot + trim + series and maps the sum to blade angles
// through the aircraft's rigging.
//
// Sign conventions (body FRD): q > 0 nose up, p > 0 right wing down,
// r > 0 nose right. Forward cyclic pitches nose down, right cyclic rolls
// right, right pedal yaws right, collective up climbs.
#include <array>
#include <cstdint>

namespace hsim::afcs {

enum Axis : std::uint8_t { kLon = 0, kLat = 1, kCollective = 2, kPedal = 3, kAxes = 4 };

// What the AFCS computer senses (from the dynamics state; sensor models can
// be put in between without changing this struct).
struct Sensors {
  double roll_rad = 0.0;
  double pitch_rad = 0.0;
  double heading_rad = 0.0;
  double p_radps = 0.0;
  double q_radps = 0.0;
  double r_radps = 0.0;
  double airspeed_mps = 0.0;     // indicated (true, sea-level density here)
  double baro_altitude_m = 0.0;  // above mean sea level
  double radar_height_m = 0.0;   // above the surface below (sea or deck)
  bool radar_valid = true;
  double climb_rate_mps = 0.0;  // up positive
  bool weight_on_wheels = false;
};

struct PilotInput {
  std::array<double, kAxes> stick{0.0, 0.0, 0.5, 0.0};  // physical inceptor positions
  bool trim_release = false;                            // force-trim release held: the pilot is flying the attitude
  std::array<std::int8_t, 2> beep{0, 0};  // beep trim 4-way: [lon: -1 aft / +1 fwd, lat: -1 left / +1 right]
  bool hands_on_collective = false;
  bool hands_on_pedals = false;
};

// Mode requests (panel buttons). The AFCS decides what is actually engaged.
struct ModeRequest {
  bool sas = true;             // pitch, roll and yaw rate damping
  bool attitude_hold = false;  // pitch and roll attitude retention
  bool altitude_hold = false;
  bool altitude_radar = false;  // hold radar height instead of barometric altitude
  bool heading_hold = false;
  bool airspeed_hold = false;
};

struct Gains {
  // Rate damping, normalised stick per rad/s of body rate. With the AW101
  // rigging (22 deg of theta1s, 16 deg of theta1c, 32 deg of tail collective
  // over the full travel) these are about 0.2 deg of cyclic per deg/s in
  // pitch, 0.1 deg/(deg/s) in roll and 0.3 deg/(deg/s) of tail pitch in yaw.
  double k_q = 1.0, k_p = 0.7, k_r = 1.0;
  // Yaw-rate washout time constant, s (a steady turn is not opposed).
  double yaw_washout_s = 4.0;
  // Attitude retention, normalised stick per rad.
  double k_theta = 0.9, k_phi = 0.6;
  // Altitude hold (collective trim), PI + climb-rate damping.
  double k_h = 0.010, k_h_i = 0.0015, k_hdot = 0.045;
  // Heading hold: pedal (below handover speed) per rad of heading error, and
  // bank angle per rad of heading error above it.
  double k_psi_pedal = 0.8, k_psi_pedal_i = 0.08;
  double k_psi_bank = 1.2;
  double max_bank_rad = 0.26;
  double heading_handover_mps = 20.6;  // 40 kt
  // Airspeed hold: pitch attitude per m/s of airspeed error (PI).
  double k_v = 0.012, k_v_i = 0.0012;
  double max_pitch_ref_rad = 0.17;
};

struct Limits {
  // Series actuator authority per axis, normalised stick units (10% of the
  // full control range: SH-60 SAS actuators, NAVEDTRA 14009 "Aviation
  // Electricity and Electronics", ch. 8).
  std::array<double, kAxes> series_authority{0.2, 0.2, 0.1, 0.2};
  // Parallel trim actuator rate limits, normalised units per second.
  std::array<double, kAxes> trim_rate_per_s{0.10, 0.10, 0.08, 0.10};
  // Trim actuator travel.
  std::array<double, kAxes> trim_min{-1.0, -1.0, 0.0, -1.0};
  std::array<double, kAxes> trim_max{1.0, 1.0, 1.0, 1.0};
  // When a mode drops out, its series command fades to zero over this time,
  // so the step on disengagement is bounded by authority * dt / fade.
  double fade_s = 0.5;
  // Beep trim rate, normalised units per second.
  double beep_rate_per_s = 0.05;
};

struct Params {
  Gains gains;
  Limits limits;
  // "additive": spring-centred sticks; the trim position is added to the
  // pilot's deflection from centre. "backdriven": a control-loading rig moves
  // the stick to the trim position; the stick position already contains it.
  bool backdriven_sticks = false;
};

struct State {
  std::array<double, kAxes> trim{0.0, 0.0, 0.5, 0.0};    // parallel actuator positions
  std::array<double, kAxes> series{0.0, 0.0, 0.0, 0.0};  // series actuator commands
  double yaw_washout = 0.0;                              // high-passed yaw rate state
  double theta_ref_rad = 0.0, phi_ref_rad = 0.0, psi_ref_rad = 0.0;
  double alt_ref_m = 0.0, v_ref_mps = 0.0;
  double alt_int = 0.0, psi_int = 0.0, v_int = 0.0;
  bool att_engaged = false, alt_engaged = false, hdg_engaged = false, ias_engaged = false, sas_engaged = false;
  std::array<std::uint32_t, kAxes> series_saturations{};  // steps spent at the authority limit
};

struct Output {
  // Effective control positions sent to the rigging, normalised.
  std::array<double, kAxes> control{0.0, 0.0, 0.5, 0.0};
  std::array<double, kAxes> series{0.0, 0.0, 0.0, 0.0};
  std::array<double, kAxes> trim{0.0, 0.0, 0.5, 0.0};
  bool sas = false, attitude = false, altitude = false, heading = false, airspeed = false;
};

// Initialises a state so that the AFCS output equals `stick` with no series
// command (trim at the stick position in backdriven mode, at centre otherwise).
State initial_state(const Params& p, const PilotInput& pilot, const Sensors& s) noexcept;

// One AFCS update. `dt_s` is this task's period. Never allocates or throws.
Output step(const Params& p, State& st, const ModeRequest& modes, const PilotInput& pilot, const Sensors& s,
            double dt_s) noexcept;

// Effective control positions for a given pilot input and AFCS state (what
// the dynamics task computes every tick from the newest AFCS output).
std::array<double, kAxes> mix(const Params& p, const PilotInput& pilot, const std::array<double, kAxes>& trim,
                              const std::array<double, kAxes>& series) noexcept;

}  // namespace hsim::afcs
