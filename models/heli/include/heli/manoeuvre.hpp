#pragma once
// Open-loop manoeuvres from a trimmed state: control doublets (the checks of
// the reference system's figures 2-7: longitudinal and lateral doublets at
// 80 kt, 3,000 ft). Records time histories; not for the periodic path.
#include <string>
#include <vector>

#include "heli/trim.hpp"

namespace hsim::heli {

enum class Axis { longitudinal, lateral, collective, pedal };
bool parse_axis(const std::string& name, Axis& out) noexcept;
const char* to_string(Axis a) noexcept;

// The blade angles for inceptor positions `pilot` flown from `trim`: the
// trim's angles plus the rigging's change from the trim's positions (which
// may lie outside the rigging's nominal travel, so the change is applied as
// an increment and the trim itself is exact).
BladeAngles blade_angles_from_trim(const Rigging& rig, const TrimResult& trim, const PilotControls& pilot) noexcept;

struct DoubletSpec {
  Axis axis = Axis::longitudinal;
  double amplitude = 0.1;    // inceptor units: fraction of full travel (cyclic/pedal -1..1, collective 0..1)
  double width_s = 1.0;      // each half of the doublet
  double start_s = 1.0;      // hold the trim this long first
  double duration_s = 10.0;  // total record length
  // The first half moves the inceptor in its positive sense (forward, right,
  // up, right pedal), the second half the other way, then back to trim.
};

struct Sample {
  double time_s = 0.0;
  double roll_rad = 0.0, pitch_rad = 0.0, yaw_rad = 0.0;
  Vec3 rates_body_radps = Vec3::Zero();   // p, q, r
  Vec3 velocity_body_mps = Vec3::Zero();  // u, v, w
  double airspeed_mps = 0.0;
  double climb_mps = 0.0;
  PilotControls pilot;
  BladeAngles controls;
  double rotor_speed_radps = 0.0;
  double power_W = 0.0;
};

struct DoubletResult {
  Status status = Status::ok;   // not ok: the run stopped there
  std::vector<Sample> samples;  // one per output interval
};

// Flies the doublet from trim.state with trim.controls (open loop, no AFCS),
// recording every record_every steps.
DoubletResult fly_doublet(const Model& model, const TrimResult& trim, const TrimTarget& target, const DoubletSpec& spec,
                          int record_every = 4);

}  // namespace hsim::heli
