#include "tasks/pilot_task.hpp"
#include "tasks/task_parts.hpp"

namespace hsim::tasks {

pilot::Situation PilotTask::situation(const SimState& s) noexcept {
  pilot::Situation sit;
  // The pilot flies relative to the ship's mean deck, not its heaving
  // and rolling surface (the deck motion is what the landing period is for).
  sit.rel_position_m = s.mean_rel_pos_m;
  sit.rel_velocity_mps = s.mean_rel_vel_mps;
  sit.height_over_deck_m = s.wheel_height_over_mean_deck_m;
  sit.height_over_moving_deck_m = s.wheel_height_over_deck_m;
  sit.climb_rel_moving_deck_mps = -s.rel_vel_mps[2];
  sit.roll_rad = s.roll_rad;
  sit.pitch_rad = s.pitch_rad;
  sit.heading_rad = s.heading_rad;
  sit.p_radps = s.omega_body_radps[0];
  sit.q_radps = s.omega_body_radps[1];
  sit.r_radps = s.omega_body_radps[2];
  sit.ship_heading_rad = s.ship_heading_rad;
  sit.ship_speed_mps = s.ship_speed_mps;
  sit.airspeed_mps = s.airspeed_mps;
  sit.landing_period = s.deck_cue == ship::LandingCue::kGreen;
  sit.wheels_in_contact = s.legs_on_deck;
  sit.wheels_total = s.legs_total;
  return sit;
}

void PilotTask::step(const rt::TickContext& ctx) noexcept {
  SimState s;
  if (io_.state_sub.read(s) == 0) return;
  PilotOut po;
  po.seq = ++seq_;
  po.t_sample_ns = ctx.release_time_ns;
  if (!flies_ && !s.autopilot_engaged) {
    po.stick = trim_.stick;  // hands off at the trim position
    io_.pilot_pub.publish(po);
    return;
  }
  const pilot::Command c = pilot::step(params_, trim_, st_, situation(s), ctx.period_s);
  po.stick = c.stick;
  po.phase = static_cast<int>(c.phase);
  po.target_m = c.target_position_m;
  io_.pilot_pub.publish(po);
}

std::unique_ptr<rt::Task> make_pilot_task(TaskParts& p) {
  return std::make_unique<PilotTask>(p.setup.pilot, p.trim, p.setup.scenario.autopilot,
                                     PilotTask::Io{p.data.state, p.data.pilot});
}

}  // namespace hsim::tasks
