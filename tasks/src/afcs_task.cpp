#include "tasks/afcs_task.hpp"
#include "tasks/task_parts.hpp"

namespace hsim::tasks {

AfcsTask::AfcsTask(const afcs::Params& params, const afcs::ModeRequest& modes, const std::array<double, 4>& trim_stick,
                   Io io) noexcept
    : params_(params), modes_(modes), trim_stick_(trim_stick), io_(io) {
  afcs::PilotInput pin;
  pin.stick = trim_stick;
  st_ = afcs::initial_state(params_, pin, afcs::Sensors{});
}

afcs::Sensors AfcsTask::sensors(const SimState& s) noexcept {
  afcs::Sensors sen;
  sen.roll_rad = s.roll_rad;
  sen.pitch_rad = s.pitch_rad;
  sen.heading_rad = s.heading_rad;
  sen.p_radps = s.omega_body_radps[0];
  sen.q_radps = s.omega_body_radps[1];
  sen.r_radps = s.omega_body_radps[2];
  sen.airspeed_mps = s.airspeed_mps;
  sen.baro_altitude_m = -s.pos_ned_m[2];
  sen.radar_height_m = s.radar_height_m;
  sen.climb_rate_mps = s.climb_rate_mps;
  sen.weight_on_wheels = s.legs_on_deck > 0;
  return sen;
}

void AfcsTask::restart(const Restart& r) noexcept {
  trim_stick_ = r.trim.stick;
  afcs::PilotInput pin;
  pin.stick = trim_stick_;
  st_ = afcs::initial_state(params_, pin, afcs::Sensors{});
}

afcs::ModeRequest AfcsTask::modes_of(std::uint32_t bits) noexcept {
  afcs::ModeRequest m;
  for (const AfcsModeName& n : kAfcsModeNames) m.*n.mode = (bits & n.bit) != 0;
  return m;
}

void AfcsTask::step(const rt::TickContext& ctx) noexcept {
  SimState s;
  if (io_.state_sub.read(s) == 0) return;
  SelectionOut c;
  c.stick = trim_stick_;
  io_.selection_sub.read(c);
  // The AFCS sees the stick as the dynamics step flew it; while a human
  // flies, also the cyclic's force-trim release and beep trim, and the
  // inceptor fail-safe "hold_attitude" engages the attitude hold.
  afcs::PilotInput pin;
  pin.stick = c.stick;
  if (c.afcs_failed) {
    // The computer has failed: the series actuators centre, the parallel
    // trim stays where it was.
    AfcsOut ao;
    ao.seq = ++seq_;
    ao.trim = st_.trim;
    io_.afcs_pub.publish(ao);
    return;
  }
  afcs::ModeRequest modes = (c.afcs_modes & kAfcsSetByIos) != 0 ? modes_of(c.afcs_modes) : modes_;
  if (c.human_in_control) {
    pin.trim_release = c.trim_release;
    pin.beep = c.beep;
    if (c.hold_attitude) modes.attitude_hold = true;
  }
  const afcs::Output o = afcs::step(params_, st_, modes, pin, sensors(s), ctx.period_s);
  AfcsOut ao;
  ao.seq = ++seq_;
  ao.trim = st_.trim;
  ao.series = o.series;
  ao.sas = o.sas;
  ao.attitude = o.attitude;
  ao.altitude = o.altitude;
  ao.heading = o.heading;
  ao.airspeed = o.airspeed;
  ao.series_saturated_steps = st_.series_saturations;
  io_.afcs_pub.publish(ao);
}

std::unique_ptr<rt::Task> make_afcs_task(TaskParts& p) {
  return std::make_unique<AfcsTask>(p.setup.afcs, p.setup.afcs_modes, p.trim.stick,
                                    AfcsTask::Io{p.data.state, p.data.selection, p.data.afcs});
}

}  // namespace hsim::tasks
