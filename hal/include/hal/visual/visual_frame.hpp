#pragma once
// One visual frame: everything an image generator, a HUD and the latency
// tools need from one state of the simulation. Plain doubles and arrays (hal
// does not depend on the models or Eigen), SI units, frames as in
// models/common/include/common/frames.hpp:
//
//   world  NED (x north, y east, z down), origin on the mean sea surface at the
//          geodetic point VisualOrigin (see visual_geodesy.hpp for the mapping
//          to latitude/longitude/altitude);
//   body   FRD (x forward, y right, z down), origin at the helicopter CG;
//   ship   FRD (x bow, y starboard, z down), origin at the ship reference point.
//
// Quaternions are stored w, x, y, z and map body vectors to world vectors
// (v_world = q_world_body * v_body). Euler angles are the aerospace 3-2-1
// sequence relative to world NED (yaw psi, pitch theta, roll phi).
//
// Timestamps are CLOCK_MONOTONIC nanoseconds (rt::Nanos); 0 means "not
// measured". The wire layout of this struct is docs/hsim-visual.md.
#include <array>
#include <cstdint>
#include <type_traits>

namespace hsim::hal {

inline constexpr std::size_t kMaxVisualBlades = 8;

// The landing-period cue shown on the HUD (from the ship's deck-motion monitor).
enum class LandingCue : std::uint32_t {
  kUnavailable = 0,  // no deck-motion monitor or not enough history
  kNoGo = 1,         // deck motion above the limits
  kCaution = 2,      // within limits but a quiescent period is ending
  kGo = 3,           // quiescent period: land now
};

struct VisualHeli {
  // Geodetic position of the CG (WGS-84; radians, metres above the ellipsoid),
  // derived from position_ned_m by geodetic_from_ned().
  double latitude_rad = 0.0;
  double longitude_rad = 0.0;
  double altitude_m = 0.0;
  std::array<double, 3> position_ned_m{};
  std::array<double, 4> q_world_body{1.0, 0.0, 0.0, 0.0};  // w, x, y, z
  double roll_rad = 0.0;                                   // Euler 3-2-1 of q_world_body
  double pitch_rad = 0.0;
  double yaw_rad = 0.0;  // true heading, (-pi, pi]
  std::array<double, 3> velocity_ned_mps{};
  std::array<double, 3> omega_body_radps{};          // p, q, r
  std::array<double, 3> specific_force_body_mps2{};  // accelerometer at the CG (1 g up in hover: z = -9.81)
  // Main rotor: azimuth of blade 0 (0 = over the tail, positive in the
  // direction of rotation), speed, per-blade flap angle (positive up).
  double rotor_azimuth_rad = 0.0;
  double rotor_omega_radps = 0.0;
  double tail_rotor_azimuth_rad = 0.0;
  std::uint32_t blade_count = 0;  // <= kMaxVisualBlades; entries past it are 0
  std::array<double, kMaxVisualBlades> blade_flap_rad{};
  // Pilot controls, normalised: collective 0 (down) .. 1 (up); cyclic and
  // pedals -1 .. +1, positive = stick aft (longitudinal), stick right
  // (lateral), right pedal forward (pedals).
  double collective = 0.0;
  double cyclic_longitudinal = 0.0;
  double cyclic_lateral = 0.0;
  double pedals = 0.0;
  bool weight_on_wheels = false;
};

struct VisualShip {
  double latitude_rad = 0.0;
  double longitude_rad = 0.0;
  double altitude_m = 0.0;
  std::array<double, 3> position_ned_m{};  // ship reference point
  std::array<double, 4> q_world_ship{1.0, 0.0, 0.0, 0.0};
  double roll_rad = 0.0;
  double pitch_rad = 0.0;
  double yaw_rad = 0.0;
  std::array<double, 3> velocity_ned_mps{};
  std::array<double, 3> omega_world_radps{};
  // Deck state at the landing spot (world NED).
  std::array<double, 3> spot_position_ned_m{};
  std::array<double, 3> spot_velocity_ned_mps{};
};

struct VisualHud {
  // HUD attitude and heading are VisualHeli roll/pitch/yaw.
  double airspeed_mps = 0.0;        // true airspeed
  double radar_height_m = 0.0;      // radar altimeter: height over the deck when above it, else over the sea
  double vertical_speed_mps = 0.0;  // positive up (= -velocity_ned.z)
  double torque_fraction = 0.0;     // main rotor torque / maximum continuous torque
  double deck_roll_rad = 0.0;       // deck attitude relative to the horizon
  double deck_pitch_rad = 0.0;
  LandingCue landing_cue = LandingCue::kUnavailable;
  double landing_period_remaining_s = -1.0;  // remaining quiescent time, < 0 = unknown
  double distance_to_spot_m = 0.0;           // horizontal distance CG -> landing spot
  double bearing_to_spot_rad = 0.0;          // true bearing CG -> spot, [0, 2 pi)
};

// The latency chain of one frame, CLOCK_MONOTONIC ns (durations in ns).
// Definitions: docs/visual.md, "Latency".
struct VisualTimestamps {
  std::int64_t inceptor_rx_ns = 0;    // kernel receive time of the inceptor sample inceptor_seq
  std::int64_t dynamics_read_ns = 0;  // the dynamics step whose state this is read that sample
  std::int64_t dynamics_cpu_ns = 0;   // CPU time of that step from the read to its end (0 = not measured)
  std::int64_t dynamics_end_ns = 0;   // end of that dynamics step (state published)
  std::int64_t visual_start_ns = 0;   // the visual job started
  std::int64_t visual_send_ns = 0;    // just before the first send() of this frame (set by VisualLink)
};

struct VisualFrame {
  std::uint64_t seq = 0;    // visual frame counter (+1 per frame)
  std::uint64_t tick = 0;   // executive base tick of the dynamics step
  double sim_time_s = 0.0;  // simulated time of the state
  double utc_s = 0.0;       // its UTC, seconds since 1970-01-01T00:00:00Z (the scenario's place.utc + sim_time_s)
  std::uint64_t inceptor_seq = 0;         // sequence number of the inceptor sample the state was computed from
  std::uint64_t inceptor_first_tick = 0;  // tick at which the dynamics first read that sample
  VisualTimestamps t;
  VisualHeli heli;
  VisualShip ship;
  VisualHud hud;
};

static_assert(std::is_trivially_copyable_v<VisualFrame>);

}  // namespace hsim::hal
