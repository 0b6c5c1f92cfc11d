#pragma once
// Trim by a chain of PID regulators flying the model in closed loop, after
// the NASA pilot-vehicle loop structure (see README): climb rate/altitude ->
// collective; speed -> pitch attitude -> longitudinal cyclic; lateral speed
// -> roll attitude -> lateral cyclic; heading -> yaw rate -> pedal.
// Deterministic: the same target gives the same result bit for bit.
#include <string>

#include "heli/model.hpp"

namespace hsim::heli {

struct TrimTarget {
  double speed_kt = 0.0;  // true airspeed along the heading (no wind)
  double altitude_m = 0.0;
  double heading_rad = 0.0;
  double climb_mps = 0.0;          // positive up
  double lateral_speed_mps = 0.0;  // body-heading lateral ground speed (0 = no sideslip)
  Vec3 wind_ned_mps = Vec3::Zero();
  double height_above_surface_m = 1e9;  // ground effect (1e9: out of ground effect)
  // A wind that varies in space, flown through during the trim (Environment::
  // air_field); the regulators still measure their speeds against
  // wind_ned_mps (the field's free stream). Null: the uniform wind.
  const common::AirField* air_field = nullptr;
};

struct TrimOptions {
  double dt_s = 0.0;          // 0: the model's nominal step (110 per revolution)
  double max_time_s = 120.0;  // simulated time before giving up
  // Convergence, on whole-revolution averages with the controls frozen:
  double accel_tol_mps2 = 0.05;     // each CG acceleration component (0.005 g)
  double alpha_tol_radps2 = 0.005;  // each angular acceleration component (0.3 deg/s^2)
  double rate_tol_radps = 0.002;    // each body rate
  double speed_tol_mps = 0.1;       // airspeed and lateral speed errors
  double climb_tol_mps = 0.05;
  double rotor_speed_tol = 0.002;  // relative rotor-speed error
  int check_revolutions = 2;       // length of the frozen-control check
  // Optional observer, called once per revolution (progress, diagnostics).
  void (*monitor)(const State&, const BladeAngles&, const Outputs&, void*) = nullptr;
  void* monitor_context = nullptr;
};

struct TrimResult {
  bool converged = false;
  std::string message;
  State state;  // at the end of the check, ready to continue a simulation
  BladeAngles controls;
  PilotControls pilot;                                    // the same, as inceptor positions
  Outputs averaged;                                       // whole-revolution averages over the check
  double pitch_rad = 0.0, roll_rad = 0.0, yaw_rad = 0.0;  // averaged attitude
  double residual_accel_mps2 = 0.0;                       // largest |component|, averaged over the check
  double residual_alpha_radps2 = 0.0;
  double residual_rate_radps = 0.0;
  double simulated_s = 0.0;
  int steps = 0;
};

TrimResult trim(const Model& model, const TrimTarget& target, const TrimOptions& options = {});

// Initial guesses from momentum theory and quasi-steady flapping, used by
// trim() to start its loops.
BladeAngles trim_guess(const Model& model, const TrimTarget& target);

}  // namespace hsim::heli
