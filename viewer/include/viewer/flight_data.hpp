#pragma once
// What the HUD and the instruments show, in the cockpit's units, from a
// frame and its scene: pure arithmetic (tested without a window).
#include <cstdint>

#include "hal/visual/visual_frame.hpp"
#include "hal/visual/visual_scene.hpp"

namespace hsim::viewer {

struct FlightData {
  double airspeed_kt = 0.0;
  double groundspeed_kt = 0.0;
  double radar_height_ft = 0.0;
  double wheels_over_deck_ft = 0.0;  // lowest wheel over the deck plane at the spot (negative: below)
  double altitude_ft = 0.0;          // CG over the mean sea surface
  double heading_deg = 0.0;          // [0, 360)
  double pitch_deg = 0.0, roll_deg = 0.0;
  double vertical_speed_fpm = 0.0;
  double turn_rate_dps = 0.0;  // heading rate (standard rate 3 deg/s)
  double slip_ball = 0.0;      // lateral specific force over vertical: the ball's deflection, right positive
  double torque_pct = 0.0;
  double torque_limit_pct = 100.0;
  double rotor_pct = 0.0;
  // The landing spot: ahead (+) / behind and right (+) / left of the CG in
  // the ship's axes, its distance and bearing, and the closure rate.
  double spot_ahead_m = 0.0, spot_right_m = 0.0;
  double spot_distance_m = 0.0;
  double spot_bearing_deg = 0.0;           // true, [0, 360)
  double spot_relative_bearing_deg = 0.0;  // from the nose, (-180, 180]
  double closure_kt = 0.0;                 // positive: closing on the spot (horizontal)
  hal::LandingCue cue = hal::LandingCue::kUnavailable;
  double quiescent_s = -1.0;  // remaining quiescent period, < 0 unknown
  bool on_deck = false;
};

FlightData flight_data(const hal::VisualFrame& f, const hal::VisualScene& s) noexcept;

}  // namespace hsim::viewer
