#include "heli/manoeuvre.hpp"

#include <algorithm>
#include <cmath>

#include "common/frames.hpp"

namespace hsim::heli {

bool parse_axis(const std::string& name, Axis& out) noexcept {
  if (name == "longitudinal")
    out = Axis::longitudinal;
  else if (name == "lateral")
    out = Axis::lateral;
  else if (name == "collective")
    out = Axis::collective;
  else if (name == "pedal")
    out = Axis::pedal;
  else
    return false;
  return true;
}

const char* to_string(Axis a) noexcept {
  switch (a) {
    case Axis::longitudinal: return "longitudinal";
    case Axis::lateral: return "lateral";
    case Axis::collective: return "collective";
    case Axis::pedal: return "pedal";
  }
  return "?";
}

BladeAngles blade_angles_from_trim(const Rigging& rig, const TrimResult& trim, const PilotControls& pilot) noexcept {
  const BladeAngles& trim_b = trim.controls;
  const BladeAngles moved = blade_angles(rig, pilot);
  const BladeAngles at_trim = blade_angles(rig, trim.pilot);
  BladeAngles b;
  b.theta0_rad = trim_b.theta0_rad + (moved.theta0_rad - at_trim.theta0_rad);
  b.theta1c_rad = trim_b.theta1c_rad + (moved.theta1c_rad - at_trim.theta1c_rad);
  b.theta1s_rad = trim_b.theta1s_rad + (moved.theta1s_rad - at_trim.theta1s_rad);
  b.tail_collective_rad = trim_b.tail_collective_rad + (moved.tail_collective_rad - at_trim.tail_collective_rad);
  return b;
}

DoubletResult fly_doublet(const Model& model, const TrimResult& trim, const TrimTarget& target, const DoubletSpec& spec,
                          int record_every) {
  DoubletResult res;
  const Params& p = model.params();
  const double dt = model.nominal_dt_s();
  State s = trim.state;
  const double t0 = s.time_s;
  Inputs in;
  in.env.wind_ned_mps = target.wind_ned_mps;
  in.env.height_above_surface_m = target.height_above_surface_m;
  Outputs o;
  const int n = static_cast<int>(std::ceil(spec.duration_s / dt));
  res.samples.reserve(static_cast<std::size_t>(n / std::max(record_every, 1) + 2));
  for (int i = 0; i <= n; ++i) {
    const double t = s.time_s - t0;
    double delta = 0.0;
    if (t >= spec.start_s && t < spec.start_s + spec.width_s)
      delta = spec.amplitude;
    else if (t >= spec.start_s + spec.width_s && t < spec.start_s + 2.0 * spec.width_s)
      delta = -spec.amplitude;
    PilotControls pc = trim.pilot;
    switch (spec.axis) {
      case Axis::longitudinal: pc.long_cyclic += delta; break;
      case Axis::lateral: pc.lat_cyclic += delta; break;
      case Axis::collective: pc.collective += delta; break;
      case Axis::pedal: pc.pedal += delta; break;
    }
    in.controls = blade_angles_from_trim(p.rigging, trim, pc);
    in.env.altitude_m = -s.body.position_ned_m.z();
    const Status st = model.step(s, in, dt, &o);
    if (st != Status::ok) {
      res.status = st;
      return res;
    }
    if (i % std::max(record_every, 1) == 0) {
      Sample sm;
      sm.time_s = t;
      const frames::Euler e = frames::euler_from_quat(s.body.q_world_body);
      sm.roll_rad = e.roll_rad;
      sm.pitch_rad = e.pitch_rad;
      sm.yaw_rad = e.yaw_rad;
      sm.rates_body_radps = s.body.omega_body_radps;
      sm.velocity_body_mps = s.body.q_world_body.conjugate() * s.body.velocity_ned_mps;
      sm.airspeed_mps = o.airspeed_mps;
      sm.climb_mps = -s.body.velocity_ned_mps.z();
      sm.pilot = pilot_controls(p.rigging, in.controls);
      sm.controls = in.controls;
      sm.rotor_speed_radps = o.rotor_speed_radps;
      sm.power_W = o.total_shaft_power_W;
      res.samples.push_back(sm);
    }
  }
  return res;
}

}  // namespace hsim::heli
