#include "tasks/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include <fmt/format.h>

#include "common/frames.hpp"
#include "common/units.hpp"
#include "rt/time.hpp"
#include "tasks/schedule.hpp"

namespace hsim::tasks {

using frames::Quat;
using frames::Vec3;

const char* to_string(MissionResult r) noexcept {
  switch (r) {
    case MissionResult::kInProgress: return "in_progress";
    case MissionResult::kLanded: return "landed";
    case MissionResult::kWavedOff: return "waved_off";
    case MissionResult::kCrashed: return "crashed";
    case MissionResult::kDitched: return "ditched";
    case MissionResult::kTimedOut: return "timed_out";
  }
  return "?";
}

namespace {

// A touchdown harder than this is a crash (about twice the sink speed the
// automatic pilot aims for, and above the 1.5 m/s landing criterion).
constexpr double kCrashSinkSpeed_mps = 3.0;
// Rolled or pitched this far relative to the deck while on it: a roll-over.
constexpr double kCrashAttitude_rad = 0.35;

Quat yaw_only(double heading) { return Quat(Eigen::AngleAxisd(heading, Vec3::UnitZ())); }

void put(std::array<double, 3>& a, const Vec3& v) { a = {v.x(), v.y(), v.z()}; }
void put(std::array<double, 4>& a, const Quat& q) { a = {q.w(), q.x(), q.y(), q.z()}; }

void set_reason(MissionStatus& m, const char* text) noexcept {
  std::snprintf(m.reason, sizeof m.reason, "%s", text);
}

}  // namespace

// ---------------------------------------------------------------- dynamics
class Simulation::Dynamics final : public rt::Task {
 public:
  explicit Dynamics(Simulation& sim)
      : sim_(sim), monitor_(sim.setup_.ship.monitor, 0.0), flown_(sim.pilot_trim_.stick) {
    // Fixed storage, sized here (off the periodic path).
    if (sim.setup_.inceptors != nullptr) {
      age_.resize(std::min<std::size_t>(sim.setup_.inceptor_sources, 32));
      age_first_ = std::make_unique<hal::InputAgeStats>();
    }
  }

  heli::State heli_state;
  contact::ContactState contact_state;

  void step(const rt::TickContext& ctx) noexcept override {
    const double dt = ctx.dt_s;
    const double t = static_cast<double>(ctx.tick) * dt;
    const bool real_clock = ctx.wake_time_ns != ctx.release_time_ns || ctx.release_time_ns > 1'000'000'000'000LL;

    // Inputs of this step: read once, at its start.
    PilotOut po;
    po.stick = sim_.pilot_trim_.stick;
    sim_.pilot_out_.read(po);
    hal::InceptorSample is;
    const bool have_inceptors = sim_.read_inceptors(is);
    const std::int64_t read_ns = real_clock ? rt::monotonic_now() : 0;
    const std::int64_t cpu0_ns = real_clock ? rt::thread_cpu_now() : 0;
    std::int64_t rx_ns = read_ns;  // the automatic pilot's sample is read as it is made
    if (have_inceptors) use_inceptors(is, read_ns, po, rx_ns, t);
    if (read_ns != 0 && sim_.mono_at_t0_ns_.load(std::memory_order_relaxed) == 0) {
      // The release of tick k is at t0 + k dt on the real clock.
      sim_.mono_at_t0_ns_.store(ctx.release_time_ns - std::llround(t * 1e9), std::memory_order_relaxed);
    }
    AfcsOut ao;
    sim_.afcs_out_.read(ao);
    afcs::PilotInput pin;
    pin.stick = po.stick;
    const std::array<double, 4> c = afcs::mix(sim_.setup_.afcs, pin, ao.trim, ao.series);
    const heli::PilotControls pc{c[0], c[1], c[2], c[3]};
    heli::Inputs in;
    in.controls = heli::blade_angles(sim_.setup_.aircraft.rigging, pc);

    // The ship and its deck at this step.
    sim_.ship_->step(dt);
    const common::DeckState deck = sim_.ship_->deck();

    // Environment: ground effect from the surface below the hub (the deck
    // when the hub is over it, else the mean sea surface).
    const common::BodyKinematics& body = heli_state.body;
    const Vec3 hub = body.point_position_ned(sim_.setup_.aircraft.main_rotor.hub_position_body_m);
    const Vec3 hub_deck = deck.to_deck(hub);
    const bool over_deck = deck.inside(hub_deck);
    const double radar_h = over_deck ? -hub_deck.z() : -hub.z();
    in.env.height_above_surface_m = std::max(radar_h, 0.1);
    in.env.altitude_m = -body.position_ned_m.z();
    const double wind_from = units::deg_to_rad(sim_.setup_.scenario.wind_from_deg);
    const double wind = units::kt_to_mps(sim_.setup_.scenario.wind_speed_kt);
    in.env.wind_ned_mps = Vec3(-wind * std::cos(wind_from), -wind * std::sin(wind_from), 0.0);

    // Contact with the deck, or with the sea (a ditching).
    const contact::Surface sea{contact::SurfaceKind::kSea, 0.0};
    const contact::ContactResult cr = sim_.contact_.evaluate(contact_state, body, deck, sea, dt);
    in.external_force_body_N = cr.force_body_N;
    in.external_moment_body_Nm = cr.moment_body_Nm;
    tracker_.update(t, cr, body, deck);
    const ship::MonitorOutput& mon = monitor_.update(deck, dt);
    if (mon.period_closed && sim_.period_count_ < sim_.periods_.size()) sim_.periods_[sim_.period_count_++] = mon.closed;

    heli::Outputs out;
    const heli::Status status = sim_.heli_.step(heli_state, in, dt, &out);

    // Publish the new state.
    SimState s;
    s.tick = ctx.tick;
    s.t_s = t + dt;
    s.inceptor_seq = po.seq;
    if (po.seq != seen_seq_ || ctx.tick == 0) {
      seen_seq_ = po.seq;
      first_tick_ = ctx.tick;
    }
    s.inceptor_first_tick = first_tick_;
    s.inceptor_read_ns = read_ns;
    s.inceptor_rx_ns = read_ns != 0 ? rx_ns : 0;
    fill(s, out, deck, mon, cr, c, po, ao, in.controls, radar_h);
    s.heli_status = static_cast<int>(status);
    s.human_in_control = mission_.taken_over;
    s.step_end_ns = real_clock ? rt::monotonic_now() : 0;
    s.step_cpu_ns = real_clock ? rt::thread_cpu_now() - cpu0_ns : 0;
    s.t_publish_ns = s.step_end_ns;
    sim_.state_.publish(s);
    if (ctx.tick % static_cast<std::uint64_t>(sim_.setup_.record_every_ticks) == 0) sim_.recorder_.push(HistoryRow{s});

    judge(s, status, cr, mon);
    if (ctx.tick % 8 == 0 || mission_.finished) sim_.mission_.publish(mission_);
    if (mission_.finished && sim_.executive_ != nullptr) sim_.executive_->stop();
  }

  const std::vector<hal::InputAgeStats>& input_age() const noexcept { return age_; }
  const hal::InputAgeStats* input_age_first_read() const noexcept { return age_first_.get(); }

 private:
  // The inceptors fly when the automatic pilot is off: every axis that has
  // had a valid input since start (valid, stale = held, failed = held while
  // the fail-safe applies); the others keep the last value flown (trim at
  // start). Input age per source and at the first read of each sample.
  void use_inceptors(const hal::InceptorSample& is, std::int64_t read_ns, PilotOut& po, std::int64_t& rx_ns, double t) noexcept {
    if (sim_.setup_.scenario.autopilot && !mission_.taken_over) watch_for_takeover(is, po, t);
    if (mission_.taken_over) {
      // The human flies; the automatic pilot's offset at the takeover fades out.
      const double fade = sim_.setup_.takeover_fade_s > 0.0
                              ? std::max(0.0, 1.0 - (t - mission_.takeover_time_s) / sim_.setup_.takeover_fade_s)
                              : 0.0;
      for (std::size_t a = 0; a < hal::kAxisCount; ++a) {
        const hal::AxisChannel& ch = is.axes[a];
        if (is_human(ch) && ch.state != hal::ChannelState::kNoSource && ch.state != hal::ChannelState::kWaiting) {
          flown_[a] = static_cast<double>(ch.value);
        }
        po.stick[a] = flown_[a] + fade * takeover_offset_[a];
      }
      po.seq = is.seq;
      if (is.t_kernel_ns > 0) rx_ns = is.t_kernel_ns;
    } else if (!sim_.setup_.scenario.autopilot) {
      for (std::size_t a = 0; a < hal::kAxisCount; ++a) {
        const hal::ChannelState st = is.axes[a].state;
        if (st == hal::ChannelState::kValid || st == hal::ChannelState::kStale || st == hal::ChannelState::kFailed) {
          flown_[a] = static_cast<double>(is.axes[a].value);
        }
      }
      po.stick = flown_;
      po.seq = is.seq;
      if (is.t_kernel_ns > 0) rx_ns = is.t_kernel_ns;
    }
    if (read_ns == 0) return;  // virtual clock: no ages
    std::array<std::int64_t, 32> newest{};
    for (std::size_t a = 0; a < hal::kAxisCount; ++a) {
      const hal::AxisChannel& ch = is.axes[a];
      if (ch.updates == 0 || ch.device >= age_.size()) continue;
      newest[ch.device] = std::max(newest[ch.device], ch.t_kernel_ns);
    }
    for (std::size_t d = 0; d < age_.size(); ++d) {
      if (newest[d] > 0) age_[d].add(read_ns - newest[d]);
    }
    if (is.seq != last_sample_seq_ && is.t_kernel_ns > 0 && age_first_) {
      last_sample_seq_ = is.seq;
      age_first_->add(read_ns - is.t_kernel_ns);
    }
  }

  bool is_human(const hal::AxisChannel& ch) const noexcept {
    return ch.device < 32 && ((sim_.setup_.human_sources >> ch.device) & 1U) != 0;
  }

  // A human inceptor that moves away from where it rested, or its AFCS
  // disengage button, takes the controls from the automatic pilot.
  void watch_for_takeover(const hal::InceptorSample& is, const PilotOut& po, double t) noexcept {
    if (sim_.setup_.takeover_threshold <= 0.0) return;
    int trigger = -2;
    for (std::size_t a = 0; a < hal::kAxisCount; ++a) {
      const hal::AxisChannel& ch = is.axes[a];
      if (ch.state != hal::ChannelState::kValid || !is_human(ch)) continue;
      const double v = static_cast<double>(ch.value);
      if (!rest_seen_[a]) {
        rest_seen_[a] = true;
        rest_[a] = v;
        continue;
      }
      const auto axis = static_cast<hal::Axis>(a);
      const double travel = hal::axis_max(axis) - hal::axis_min(axis);
      if (std::abs(v - rest_[a]) > sim_.setup_.takeover_threshold * travel) {
        trigger = static_cast<int>(a);
        break;
      }
    }
    if (trigger == -2 && is.buttons_state == hal::ChannelState::kValid && is.pressed(hal::Button::kAfcsDisengage)) trigger = -1;
    if (trigger == -2) return;
    mission_.taken_over = true;
    mission_.takeover_time_s = t;
    mission_.takeover_axis = trigger;
    // Axes the human does not drive stay where the automatic pilot left them.
    for (std::size_t a = 0; a < hal::kAxisCount; ++a) {
      const hal::AxisChannel& ch = is.axes[a];
      const bool human_axis = is_human(ch) && (ch.state == hal::ChannelState::kValid || ch.state == hal::ChannelState::kStale);
      flown_[a] = human_axis ? static_cast<double>(ch.value) : po.stick[a];
      takeover_offset_[a] = po.stick[a] - flown_[a];
    }
  }

  void fill(SimState& s, const heli::Outputs& out, const common::DeckState& deck, const ship::MonitorOutput& mon,
            const contact::ContactResult& cr, const std::array<double, 4>& c, const PilotOut& po, const AfcsOut& ao,
            const heli::BladeAngles& ba, double radar_h) const noexcept {
    const common::BodyKinematics& b = heli_state.body;
    put(s.pos_ned_m, b.position_ned_m);
    put(s.vel_ned_mps, b.velocity_ned_mps);
    put(s.q_wb, b.q_world_body);
    put(s.omega_body_radps, b.omega_body_radps);
    const frames::Euler e = frames::euler_from_quat(b.q_world_body);
    s.roll_rad = e.roll_rad;
    s.pitch_rad = e.pitch_rad;
    s.heading_rad = e.yaw_rad;
    s.airspeed_mps = out.airspeed_mps;
    s.climb_rate_mps = -b.velocity_ned_mps.z();
    s.rotor_azimuth_rad = out.azimuth_rad;
    s.rotor_speed_radps = out.rotor_speed_radps;
    s.blade_count = sim_.setup_.aircraft.main_rotor.blade_count;
    for (int i = 0; i < 8 && i < heli::kMaxBlades; ++i) s.flap_rad[static_cast<std::size_t>(i)] = out.flap_rad[static_cast<std::size_t>(i)];
    s.main_torque_Nm = out.main_rotor_torque_Nm;
    s.total_power_W = out.total_shaft_power_W;
    s.thrust_N = out.thrust_N;
    put(s.specific_force_body_mps2, out.specific_force_body_mps2);
    put(s.accel_body_mps2, out.accel_body_mps2);
    put(s.alpha_body_radps2, out.alpha_body_radps2);
    s.controls = c;
    s.pilot_stick = po.stick;
    s.afcs_series = ao.series;
    s.afcs_trim = ao.trim;
    s.blade_angles_rad = {ba.theta0_rad, ba.theta1c_rad, ba.theta1s_rad, ba.tail_collective_rad};
    const ship::ShipState& ss = sim_.ship_->state();
    s.ship_pos_ned_m = {ss.north_m, ss.east_m, 0.0};
    s.ship_heading_rad = ss.heading_rad;
    s.ship_speed_mps = std::hypot(ss.u_mps, ss.v_mps);
    const frames::Euler se = sim_.ship_->attitude();
    s.ship_roll_rad = se.roll_rad;
    s.ship_pitch_rad = se.pitch_rad;
    s.ship_heave_m = ss.wf[2];
    put(s.spot_pos_ned_m, deck.spot_position_ned_m);
    put(s.spot_vel_ned_mps, deck.spot_velocity_ned_mps);
    put(s.q_deck, deck.q_world_deck);
    s.deck_roll_deg = mon.roll_deg;
    s.deck_pitch_deg = mon.pitch_deg;
    s.deck_heave_rate_mps = mon.heave_rate_mps;
    s.deck_energy_index = mon.energy_index;
    s.deck_cue = static_cast<int>(mon.cue);
    // Relative to the spot, in the ship's heading axes (level).
    const Quat qh = yaw_only(ss.heading_rad);
    put(s.rel_pos_m, qh.conjugate() * (b.position_ned_m - deck.spot_position_ned_m));
    put(s.rel_vel_mps, qh.conjugate() * (b.velocity_ned_mps - deck.velocity_at(b.position_ned_m)));
    double lowest = 1e9;
    for (std::size_t i = 0; i < sim_.contact_.leg_count(); ++i) {
      const Vec3 p = deck.to_deck(b.point_position_ned(sim_.contact_.leg(i).position_body_m));
      lowest = std::min(lowest, -p.z());
    }
    s.wheel_height_over_deck_m = lowest;
    // The spot of the calm-water ship: low-frequency position and heading only.
    const Vec3 spot_ship = sim_.setup_.ship.deck.spot_ship_m;
    const Vec3 arm = qh * Vec3(spot_ship.x(), spot_ship.y(), 0.0);
    const Vec3 mean_spot(ss.north_m + arm.x(), ss.east_m + arm.y(), spot_ship.z());
    const Vec3 ship_vel = qh * Vec3(ss.u_mps, ss.v_mps, 0.0) + Vec3(0.0, 0.0, ss.r_radps).cross(arm);
    put(s.mean_rel_pos_m, qh.conjugate() * (b.position_ned_m - mean_spot));
    put(s.mean_rel_vel_mps, qh.conjugate() * (b.velocity_ned_mps - ship_vel));
    double lowest_mean = 1e9;
    for (std::size_t i = 0; i < sim_.contact_.leg_count(); ++i) {
      const Vec3 p = b.point_position_ned(sim_.contact_.leg(i).position_body_m);
      lowest_mean = std::min(lowest_mean, mean_spot.z() - p.z());
    }
    s.wheel_height_over_mean_deck_m = lowest_mean;
    s.radar_height_m = radar_h;
    s.legs_on_deck = static_cast<int>(cr.legs_on_deck);
    s.legs_total = static_cast<int>(cr.leg_count);
    s.ditching = cr.ditching;
    put(s.contact_force_body_N, cr.force_body_N);
    PilotOut latest;
    if (sim_.pilot_out_.read(latest) != 0) s.pilot_phase = latest.phase;
  }

  void judge(const SimState& s, heli::Status status, const contact::ContactResult& cr,
             const ship::MonitorOutput& mon) noexcept {
    MissionStatus& m = mission_;
    if (m.finished) return;
    m.t_s = s.t_s;
    m.landing = tracker_.metrics();
    const auto finish = [&](MissionResult r, const char* why) {
      m.result = r;
      m.finished = true;
      set_reason(m, why);
    };
    if (status != heli::Status::ok) {
      m.heli_status = status;
      finish(MissionResult::kCrashed, heli::to_string(status));
      return;
    }
    if (cr.ditching || s.pos_ned_m[2] > 0.0) {
      finish(MissionResult::kDitched, "contact with the sea");
      return;
    }
    const contact::LandingMetrics& lm = tracker_.metrics();
    if (lm.touched_down && m.deck_roll_at_td_deg == 0.0 && m.deck_pitch_at_td_deg == 0.0 &&
        m.rel_vertical_speed_at_td_mps == 0.0) {
      // First contact: the touchdown figures.
      m.deck_roll_at_td_deg = mon.roll_deg;
      m.deck_pitch_at_td_deg = mon.pitch_deg;
      m.deck_heave_rate_at_td_mps = mon.heave_rate_mps;
      double sink = 0.0, horiz = 0.0;
      for (std::size_t i = 0; i < lm.leg_count; ++i) {
        if (!lm.legs[i].touched) continue;
        sink = std::max(sink, lm.legs[i].sink_speed_mps);
        horiz = std::max(horiz, lm.legs[i].horizontal_speed_mps);
      }
      m.rel_vertical_speed_at_td_mps = sink > 0.0 ? sink : 1e-9;
      m.rel_horizontal_speed_at_td_mps = horiz;
      m.position_error_at_td_m = std::hypot(lm.x_from_spot_m, lm.y_from_spot_m);
      if (lm.surface == contact::SurfaceKind::kDeck && sink > kCrashSinkSpeed_mps) {
        finish(MissionResult::kCrashed, "hard landing: sink speed above 3 m/s");
        return;
      }
    }
    if (lm.touched_down && lm.surface == contact::SurfaceKind::kDeck) {
      if (std::abs(lm.roll_rel_deck_rad) > kCrashAttitude_rad) {
        finish(MissionResult::kCrashed, "roll-over on the deck");
        return;
      }
      if (!m.all_wheels_down && s.legs_on_deck >= s.legs_total && s.legs_total > 0) {
        m.all_wheels_down = true;
        m.all_down_time_s = s.t_s;
      }
      if (m.all_wheels_down) {
        m.time_on_deck_s = s.t_s - m.all_down_time_s;
        m.max_dist_from_spot_on_deck_m =
            std::max(m.max_dist_from_spot_on_deck_m, std::hypot(s.rel_pos_m[0], s.rel_pos_m[1]));
        if (!lm.stayed_on_deck) {
          finish(MissionResult::kCrashed, "left the deck after touchdown");
          return;
        }
        if (m.time_on_deck_s >= sim_.setup_.scenario.on_deck_hold_s) {
          finish(MissionResult::kLanded, "landed and stayed on the deck");
          return;
        }
      }
    }
    // The automatic pilot's wave-off counts only while it flies.
    if (!s.human_in_control && s.pilot_phase == static_cast<int>(pilot::Phase::kWaveOff) && m.result != MissionResult::kWavedOff) {
      m.result = MissionResult::kWavedOff;
      m.t_s = s.t_s;
      set_reason(m, "no landing period: waved off");
    }
    if (m.result == MissionResult::kWavedOff && s.wheel_height_over_deck_m > 25.0) {
      m.finished = true;
      return;
    }
    if (s.t_s >= sim_.setup_.scenario.duration_s) {
      finish(m.result == MissionResult::kWavedOff ? MissionResult::kWavedOff : MissionResult::kTimedOut,
             "time-out before the mission ended");
    }
  }

  Simulation& sim_;
  contact::LandingTracker tracker_;
  ship::DeckMonitor monitor_;
  MissionStatus mission_{};
  std::array<double, 4> flown_;
  std::array<bool, hal::kAxisCount> rest_seen_{};
  std::array<double, hal::kAxisCount> rest_{};
  std::array<double, hal::kAxisCount> takeover_offset_{};
  std::vector<hal::InputAgeStats> age_;
  std::unique_ptr<hal::InputAgeStats> age_first_;
  std::uint64_t last_sample_seq_ = 0;
  std::uint64_t seen_seq_ = 0;    // sample (or pilot command) the previous step read
  std::uint64_t first_tick_ = 0;  // and the tick of its first read
};

// --------------------------------------------------------------------- SAS
class Simulation::Sas final : public rt::Task {
 public:
  explicit Sas(Simulation& sim) : sim_(sim) {
    afcs::PilotInput pin;
    pin.stick = sim.pilot_trim_.stick;
    st_ = afcs::initial_state(sim.setup_.afcs, pin, afcs::Sensors{});
  }
  void step(const rt::TickContext& ctx) noexcept override {
    SimState s;
    if (sim_.state_.read(s) == 0) return;
    PilotOut po;
    po.stick = sim_.pilot_trim_.stick;
    sim_.pilot_out_.read(po);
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
    afcs::PilotInput pin;
    pin.stick = po.stick;
    afcs::ModeRequest modes = sim_.setup_.afcs_modes;
    // A human flies (the automatic pilot is off, or was taken over): the AFCS
    // sees the stick as the dynamics step flew it, and the cyclic's
    // force-trim release and 4-way beep trim from the rig or the loader.
    const bool human = sim_.human_flies(s);
    if (human) pin.stick = s.pilot_stick;
    hal::InceptorSample is;
    if (human && sim_.read_inceptors(is)) {
      if (is.buttons_state == hal::ChannelState::kValid) {
        using hal::Button;
        pin.trim_release = is.pressed(Button::kTrimRelease);
        const auto dir = [&](Button plus, Button minus) {
          return static_cast<std::int8_t>(static_cast<int>(is.pressed(plus)) - static_cast<int>(is.pressed(minus)));
        };
        pin.beep = {dir(Button::kBeepTrimFwd, Button::kBeepTrimAft), dir(Button::kBeepTrimRight, Button::kBeepTrimLeft)};
      }
      // Inceptor fail-safe "hold_attitude": the last controls are held
      // (dynamics) and the AFCS holds the attitude while it lasts.
      if (is.failsafe == hal::FailSafe::kHoldAttitude) modes.attitude_hold = true;
    }
    const afcs::Output o = afcs::step(sim_.setup_.afcs, st_, modes, pin, sen, ctx.period_s);
    AfcsOut ao;
    ao.seq = ++seq_;
    ao.trim = st_.trim;
    ao.series = o.series;
    ao.sas = o.sas;
    ao.attitude = o.attitude;
    ao.altitude = o.altitude;
    ao.heading = o.heading;
    ao.airspeed = o.airspeed;
    sim_.afcs_out_.publish(ao);
  }

 private:
  Simulation& sim_;
  afcs::State st_;
  std::uint64_t seq_ = 0;
};

// --------------------------------------------------------------- autopilot
class Simulation::Autopilot final : public rt::Task {
 public:
  explicit Autopilot(Simulation& sim) : sim_(sim) {}
  void step(const rt::TickContext& ctx) noexcept override {
    SimState s;
    if (sim_.state_.read(s) == 0) return;
    PilotOut po;
    po.seq = ++seq_;
    po.t_sample_ns = ctx.release_time_ns;
    if (!sim_.setup_.scenario.autopilot) {
      po.stick = sim_.pilot_trim_.stick;  // hands off at the trim position
      sim_.pilot_out_.publish(po);
      return;
    }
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
    sit.landing_period = s.deck_cue == static_cast<int>(ship::LandingCue::kGreen);
    sit.wheels_in_contact = s.legs_on_deck;
    sit.wheels_total = s.legs_total;
    const pilot::Command c = pilot::step(sim_.setup_.pilot, sim_.pilot_trim_, st_, sit, ctx.period_s);
    po.stick = c.stick;
    po.phase = static_cast<int>(c.phase);
    po.target_m = c.target_position_m;
    sim_.pilot_out_.publish(po);
  }

 private:
  Simulation& sim_;
  pilot::State st_;
  std::uint64_t seq_ = 0;
};


// ------------------------------------------------------------------ visual
class Simulation::Visual final : public rt::Task {
 public:
  Visual(Simulation& sim, const hal::VisualLinkConfig& cfg, rt::Nanos budget_ns)
      : sim_(sim), link(cfg), latency(budget_ns) {}

  void step(const rt::TickContext&) noexcept override {
    SimState s;
    if (sim_.state_.read(s) == 0) return;
    hal::VisualFrame f;
    f.seq = ++seq_;
    f.tick = s.tick;
    f.sim_time_s = s.t_s;
    f.inceptor_seq = s.inceptor_seq;
    f.inceptor_first_tick = s.inceptor_first_tick;
    f.t.inceptor_rx_ns = s.inceptor_rx_ns;
    f.t.dynamics_read_ns = s.inceptor_read_ns;
    f.t.dynamics_end_ns = s.step_end_ns;
    f.t.dynamics_cpu_ns = s.step_cpu_ns;
    f.t.visual_start_ns = s.step_end_ns != 0 ? rt::monotonic_now() : 0;
    hal::VisualHeli& h = f.heli;
    h.position_ned_m = s.pos_ned_m;
    h.q_world_body = s.q_wb;
    h.velocity_ned_mps = s.vel_ned_mps;
    h.omega_body_radps = s.omega_body_radps;
    h.specific_force_body_mps2 = s.specific_force_body_mps2;
    h.rotor_azimuth_rad = s.rotor_azimuth_rad;
    h.rotor_omega_radps = s.rotor_speed_radps;
    h.blade_count = static_cast<std::uint32_t>(std::min(s.blade_count, 8));
    for (std::size_t i = 0; i < h.blade_count; ++i) h.blade_flap_rad[i] = s.flap_rad[i];
    // The pilot's inceptor positions (docs/hsim-visual.md: longitudinal aft
    // positive, the simulator's forward positive).
    h.cyclic_longitudinal = -s.pilot_stick[0];
    h.cyclic_lateral = s.pilot_stick[1];
    h.collective = s.pilot_stick[2];
    h.pedals = s.pilot_stick[3];
    h.weight_on_wheels = s.legs_on_deck > 0;
    hal::VisualShip& sh = f.ship;
    sh.position_ned_m = s.ship_pos_ned_m;
    sh.q_world_ship = s.q_deck;
    sh.spot_position_ned_m = s.spot_pos_ned_m;
    sh.spot_velocity_ned_mps = s.spot_vel_ned_mps;
    sh.velocity_ned_mps = {s.ship_speed_mps * std::cos(s.ship_heading_rad), s.ship_speed_mps * std::sin(s.ship_heading_rad), 0.0};
    hal::VisualHud& hud = f.hud;
    hud.airspeed_mps = s.airspeed_mps;
    hud.radar_height_m = s.radar_height_m;
    hud.torque_fraction = s.main_torque_Nm / max_torque_Nm_;
    hud.deck_roll_rad = s.deck_roll_deg * units::kRadPerDeg;
    hud.deck_pitch_rad = s.deck_pitch_deg * units::kRadPerDeg;
    hud.landing_cue = s.deck_cue == 2 ? hal::LandingCue::kGo : (s.deck_cue == 1 ? hal::LandingCue::kCaution : hal::LandingCue::kNoGo);
    hal::complete_visual_frame(f, sim_.setup_.visual_origin);
    const hal::VisualSendResult r = link.send(f);
    if (f.t.dynamics_end_ns != 0) {
      const hal::LatencyFrame lf = latency.add(f, r.first_send_end_ns);
      if (lf.violation && violation_count < violations.size()) violations[violation_count++] = {s.tick, s.t_s, lf};
    }
  }

  Simulation& sim_;
  hal::VisualLink link;
  hal::LatencyMonitor latency;
  double max_torque_Nm_ = 1.0;
  std::array<LatencyViolation, kMaxViolations> violations{};  // fixed storage
  std::size_t violation_count = 0;

 private:
  std::uint64_t seq_ = 0;
};

// -------------------------------------------------------------- simulation
Simulation::Simulation(const SimSetup& setup)
    : setup_(setup), heli_(setup.aircraft), contact_(setup.gear) {
  // The ship first: the start position is relative to its landing spot.
  ship_ = std::make_unique<ship::ShipModel>(setup_.ship, ship::Sea(setup_.sea));
  const double heading = units::deg_to_rad(setup_.scenario.ship_heading_deg);
  const double ship_speed = units::kt_to_mps(setup_.scenario.ship_speed_kt);
  ship_->reset(0.0, 0.0, heading, ship_speed, 0.0);
  ship_->set_command({ship_speed, heading});
  const common::DeckState deck0 = ship_->deck();

  double wheel_z = 0.0;
  for (const auto& leg : setup_.gear) wheel_z = std::max(wheel_z, leg.position_body_m.z());
  const Quat qh = yaw_only(heading);
  Vec3 start = deck0.spot_position_ned_m +
               qh * Vec3(setup_.scenario.start_x_m, setup_.scenario.start_y_m, 0.0);
  start.z() = deck0.spot_position_ned_m.z() - setup_.scenario.start_height_m - wheel_z;

  heli::TrimTarget target;
  target.speed_kt = setup_.scenario.ship_speed_kt + setup_.scenario.start_speed_kt;
  target.altitude_m = -start.z();
  target.heading_rad = heading;
  const double wind_from = units::deg_to_rad(setup_.scenario.wind_from_deg);
  const double wind = units::kt_to_mps(setup_.scenario.wind_speed_kt);
  target.wind_ned_mps = Vec3(-wind * std::cos(wind_from), -wind * std::sin(wind_from), 0.0);
  heli::TrimOptions topt;
  topt.dt_s = setup_.dt_s;
  trim_ = heli::trim(heli_, target, topt);
  if (!trim_.converged) {
    throw std::runtime_error(fmt::format("cannot trim the start condition ({:.0f} kt at {:.0f} m): {}",
                                         target.speed_kt, target.altitude_m, trim_.message));
  }
  pilot_trim_.stick = {trim_.pilot.long_cyclic, trim_.pilot.lat_cyclic, trim_.pilot.collective, trim_.pilot.pedal};
  pilot_trim_.pitch_rad = trim_.pitch_rad;
  pilot_trim_.roll_rad = trim_.roll_rad;

  dynamics_ = std::make_unique<Dynamics>(*this);
  dynamics_->heli_state = trim_.state;
  dynamics_->heli_state.body.position_ned_m = start;
  dynamics_->heli_state.time_s = 0.0;
  sas_ = std::make_unique<Sas>(*this);
  autopilot_ = std::make_unique<Autopilot>(*this);
  if (!setup_.visual_link.destinations.empty()) {
    // Budget of the stick-to-display latency: one dynamics step.
    visual_ = std::make_unique<Visual>(*this, setup_.visual_link, static_cast<rt::Nanos>(std::llround(setup_.dt_s * 1e9)));
    const auto& e = setup_.aircraft.engines;
    visual_->max_torque_Nm_ = std::max(1.0, e.count * e.max_power_W / setup_.aircraft.main_rotor.omega_nominal_radps);
  }

  make_rig_tasks();

  PilotOut po;
  po.stick = pilot_trim_.stick;
  pilot_out_.publish(po);
  afcs_out_.publish(AfcsOut{});
  mission_.publish(MissionStatus{});
}

Simulation::~Simulation() { recorder_.stop(); }

std::vector<rt::TaskSpec> Simulation::task_table() const {
  std::vector<rt::TaskSpec> t;
  for (std::size_t i = 0; i < kSimTasks.size(); ++i) {
    if (i == 2 && !visual_) continue;
    rt::TaskSpec spec = kSimTasks[i];
    spec.divisor = setup_.divisors[i];
    if (spec.offset >= spec.divisor) spec.offset = 0;
    t.push_back(spec);
  }
  append_rig_tasks(t);
  return t;
}

std::vector<rt::Task*> Simulation::tasks() {
  std::vector<rt::Task*> list{dynamics_.get(), sas_.get()};
  if (visual_) list.push_back(visual_.get());
  list.push_back(autopilot_.get());
  append_rig_tasks(list);
  return list;
}

const hal::LatencyMonitor* Simulation::visual_latency() const noexcept { return visual_ ? &visual_->latency : nullptr; }
const hal::VisualLink* Simulation::visual_link() const noexcept { return visual_ ? &visual_->link : nullptr; }
std::vector<LatencyViolation> Simulation::latency_violations() const {
  if (!visual_) return {};
  return {visual_->violations.begin(), visual_->violations.begin() + static_cast<std::ptrdiff_t>(visual_->violation_count)};
}

std::size_t Simulation::input_age_sources() const noexcept { return dynamics_->input_age().size(); }
const hal::InputAgeStats* Simulation::input_age(std::size_t device) const noexcept {
  return device < dynamics_->input_age().size() ? &dynamics_->input_age()[device] : nullptr;
}
const hal::InputAgeStats* Simulation::input_age_first_read() const noexcept { return dynamics_->input_age_first_read(); }
double Simulation::sim_time_of(std::int64_t monotonic_ns) const noexcept {
  const std::int64_t t0 = mono_at_t0_ns_.load(std::memory_order_relaxed);
  return t0 == 0 ? std::nan("") : static_cast<double>(monotonic_ns - t0) * 1e-9;
}

MissionStatus Simulation::mission() const noexcept {
  MissionStatus m;
  mission_.read(m);
  return m;
}

// ----------------------------------------------------------------- history
const char* HistoryRow::csv_header() {
  return "t_s,north_m,east_m,down_m,rel_x_m,rel_y_m,rel_z_m,rel_vx_mps,rel_vy_mps,rel_vz_mps,wheel_height_m,"
         "roll_deg,pitch_deg,heading_deg,p_degps,q_degps,r_degps,airspeed_kt,climb_mps,"
         "ctl_lon,ctl_lat,ctl_col,ctl_ped,pilot_lon,pilot_lat,pilot_col,pilot_ped,"
         "sas_lon,sas_lat,sas_col,sas_ped,trim_lon,trim_lat,trim_col,trim_ped,"
         "theta0_deg,theta1c_deg,theta1s_deg,tail_deg,power_kW,torque_kNm,rotor_radps,"
         "ship_north_m,ship_east_m,ship_heading_deg,ship_speed_kt,ship_roll_deg,ship_pitch_deg,ship_heave_m,"
         "deck_roll_deg,deck_pitch_deg,deck_heave_rate_mps,deck_energy_index,deck_cue,legs_on_deck,pilot_phase,human_in_control";
}

void HistoryRow::write_csv(std::FILE* f) const {
  constexpr double d = units::kDegPerRad;
  std::fprintf(f,
               "%.4f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,"
               "%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.2f,%.3f,"
               "%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,"
               "%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,"
               "%.3f,%.3f,%.3f,%.3f,%.1f,%.2f,%.3f,"
               "%.2f,%.2f,%.2f,%.2f,%.3f,%.3f,%.3f,"
               "%.3f,%.3f,%.3f,%.3f,%d,%d,%d,%d",
               s.t_s, s.pos_ned_m[0], s.pos_ned_m[1], s.pos_ned_m[2], s.rel_pos_m[0], s.rel_pos_m[1], s.rel_pos_m[2],
               s.rel_vel_mps[0], s.rel_vel_mps[1], s.rel_vel_mps[2], s.wheel_height_over_deck_m, s.roll_rad * d,
               s.pitch_rad * d, s.heading_rad * d, s.omega_body_radps[0] * d, s.omega_body_radps[1] * d,
               s.omega_body_radps[2] * d, units::mps_to_kt(s.airspeed_mps), s.climb_rate_mps, s.controls[0],
               s.controls[1], s.controls[2], s.controls[3], s.pilot_stick[0], s.pilot_stick[1], s.pilot_stick[2],
               s.pilot_stick[3], s.afcs_series[0], s.afcs_series[1], s.afcs_series[2], s.afcs_series[3], s.afcs_trim[0],
               s.afcs_trim[1], s.afcs_trim[2], s.afcs_trim[3], s.blade_angles_rad[0] * d, s.blade_angles_rad[1] * d,
               s.blade_angles_rad[2] * d, s.blade_angles_rad[3] * d, s.total_power_W / 1e3, s.main_torque_Nm / 1e3,
               s.rotor_speed_radps, s.ship_pos_ned_m[0], s.ship_pos_ned_m[1], s.ship_heading_rad * d,
               units::mps_to_kt(s.ship_speed_mps), s.ship_roll_rad * d, s.ship_pitch_rad * d, s.ship_heave_m,
               s.deck_roll_deg, s.deck_pitch_deg, s.deck_heave_rate_mps, s.deck_energy_index, s.deck_cue,
               s.legs_on_deck, s.pilot_phase, s.human_in_control ? 1 : 0);
}

}  // namespace hsim::tasks
