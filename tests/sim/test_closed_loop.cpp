// The AFCS on the helicopter model (not on a stand-in plant), and the
// periodic path of the whole simulation.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "afcs/afcs.hpp"
#include "common/frames.hpp"
#include "common/units.hpp"
#include "config/aircraft_config.hpp"
#include "config/airwake_config.hpp"
#include "config/contact_config.hpp"
#include "config/executive_config.hpp"
#include "config/scenario_config.hpp"
#include "config/ship_config.hpp"
#include "heli/model.hpp"
#include "heli/trim.hpp"
#include "rt/alloc_counter.hpp"
#include "rt/executive.hpp"
#include "sim_test_support.hpp"
#include "tasks/simulation.hpp"

namespace {
using namespace hsim;

const heli::Params& aw101() {
  static const heli::Params p = config::load_aircraft(config::default_aircraft_path());
  return p;
}

struct Flight {
  double q_rms_after = 0.0, p_rms_after = 0.0;
  double alt_dev_max_m = 0.0, hdg_dev_max_deg = 0.0;
  heli::Status status = heli::Status::ok;
};

// 80 kt at 3,000 ft, SAS task every 2 steps, a doublet on `axis` (0 lon,
// 1 lat, -1 none), then hands off. Holds engaged per `modes`.
Flight fly(int axis, const afcs::ModeRequest& modes, double duration_s, double gust_mps = 0.0) {
  const heli::Model model(aw101());
  heli::TrimTarget target;
  target.speed_kt = 80.0;
  target.altitude_m = units::ft_to_m(3000.0);
  const heli::TrimResult tr = heli::trim(model, target);
  EXPECT_TRUE(tr.converged) << tr.message;
  heli::State st = tr.state;
  const double dt = model.nominal_dt_s();
  const std::array<double, 4> trim_stick{tr.pilot.long_cyclic, tr.pilot.lat_cyclic, tr.pilot.collective,
                                         tr.pilot.pedal};
  afcs::Params ap;
  afcs::PilotInput pin;
  pin.stick = trim_stick;
  afcs::State as = afcs::initial_state(ap, pin, afcs::Sensors{});
  afcs::Output ao;
  ao.control = trim_stick;
  const double alt0 = -st.body.position_ned_m.z();
  const double hdg0 = frames::euler_from_quat(st.body.q_world_body).yaw_rad;
  Flight f;
  double q2 = 0.0, p2 = 0.0;
  int n_after = 0;
  const int steps = static_cast<int>(duration_s / dt);
  heli::Outputs out;
  for (int i = 0; i < steps; ++i) {
    const double t = i * dt;
    pin.stick = trim_stick;
    if (axis >= 0 && t >= 1.0 && t < 3.0) pin.stick[static_cast<std::size_t>(axis)] += (t < 2.0 ? 0.05 : -0.05);
    if (i % 2 == 0) {
      const frames::Euler e = frames::euler_from_quat(st.body.q_world_body);
      afcs::Sensors s;
      s.roll_rad = e.roll_rad;
      s.pitch_rad = e.pitch_rad;
      s.heading_rad = e.yaw_rad;
      s.p_radps = st.body.omega_body_radps.x();
      s.q_radps = st.body.omega_body_radps.y();
      s.r_radps = st.body.omega_body_radps.z();
      s.airspeed_mps = i == 0 ? tr.averaged.airspeed_mps : out.airspeed_mps;
      s.baro_altitude_m = -st.body.position_ned_m.z();
      s.radar_height_m = s.baro_altitude_m;
      s.climb_rate_mps = -st.body.velocity_ned_mps.z();
      ao = afcs::step(ap, as, modes, pin, s, 2 * dt);
    }
    const auto c = afcs::mix(ap, pin, as.trim, as.series);
    heli::Inputs in;
    in.controls = heli::blade_angles(aw101().rigging, {c[0], c[1], c[2], c[3]});
    in.env.altitude_m = -st.body.position_ned_m.z();
    if (gust_mps != 0.0 && t >= 1.0 && t < 2.0) in.env.gust_ned_mps = frames::Vec3(0.0, gust_mps, -gust_mps);
    f.status = model.step(st, in, dt, &out);
    if (f.status != heli::Status::ok) break;
    if (t >= 3.0 && t < 8.0) {
      q2 += st.body.omega_body_radps.y() * st.body.omega_body_radps.y();
      p2 += st.body.omega_body_radps.x() * st.body.omega_body_radps.x();
      ++n_after;
    }
    if (t >= 1.0) {
      f.alt_dev_max_m = std::max(f.alt_dev_max_m, std::abs(-st.body.position_ned_m.z() - alt0));
      const double dh = frames::wrap_pi(frames::euler_from_quat(st.body.q_world_body).yaw_rad - hdg0);
      f.hdg_dev_max_deg = std::max(f.hdg_dev_max_deg, std::abs(units::rad_to_deg(dh)));
    }
  }
  f.q_rms_after = std::sqrt(q2 / std::max(1, n_after));
  f.p_rms_after = std::sqrt(p2 / std::max(1, n_after));
  return f;
}
}  // namespace

TEST(AfcsOnHelicopter, SasDampsPitchAndRollAfterADoublet) {
  // The rate response in the 5 s after a 5% doublet (80 kt, 3,000 ft): with
  // the SAS it must be measurably smaller than without (here: at most 70 %).
  afcs::ModeRequest off;
  off.sas = false;
  afcs::ModeRequest on;
  const Flight lon_off = fly(0, off, 8.0), lon_on = fly(0, on, 8.0);
  const Flight lat_off = fly(1, off, 8.0), lat_on = fly(1, on, 8.0);
  std::printf("pitch-rate rms after a longitudinal doublet: SAS off %.4f, on %.4f rad/s (ratio %.2f)\n",
              lon_off.q_rms_after, lon_on.q_rms_after, lon_on.q_rms_after / lon_off.q_rms_after);
  std::printf("roll-rate rms after a lateral doublet:       SAS off %.4f, on %.4f rad/s (ratio %.2f)\n",
              lat_off.p_rms_after, lat_on.p_rms_after, lat_on.p_rms_after / lat_off.p_rms_after);
  EXPECT_LT(lon_on.q_rms_after, 0.7 * lon_off.q_rms_after);
  EXPECT_LT(lat_on.p_rms_after, 0.7 * lat_off.p_rms_after);
}

TEST(AfcsOnHelicopter, HoldsKeepAltitudeAndHeadingAt80kt) {
  // Calm air, 80 kt, hands off for 60 s from trim: with the holds engaged
  // altitude stays within 3 m and heading within 1 deg. Without them (SAS
  // only) the aircraft wanders further, which shows the holds do the work.
  afcs::ModeRequest holds;
  holds.attitude_hold = holds.altitude_hold = holds.heading_hold = holds.airspeed_hold = true;
  const Flight f = fly(-1, holds, 60.0);
  const Flight free = fly(-1, afcs::ModeRequest{}, 60.0);
  std::printf("80 kt hands off, 60 s: holds on: altitude %.2f m, heading %.2f deg; SAS only: %.2f m, %.2f deg\n",
              f.alt_dev_max_m, f.hdg_dev_max_deg, free.alt_dev_max_m, free.hdg_dev_max_deg);
  EXPECT_EQ(f.status, heli::Status::ok);
  EXPECT_LT(f.alt_dev_max_m, 3.0);
  EXPECT_LT(f.hdg_dev_max_deg, 1.0);
  EXPECT_GT(free.alt_dev_max_m + free.hdg_dev_max_deg, f.alt_dev_max_m + f.hdg_dev_max_deg);
}

namespace {
// Forwards to the dynamics task and opens/closes the allocation window
// inside it. Inside the window it also gives the IOS's commands as an
// instructor would: freeze at 2000, run at 3000, a new wind at 4000, the ship
// at 4500, the automatic pilot dropped at 5000 and engaged at 5500, AFCS
// modes at 6000, engine 1 failed at 6500 and cleared at 7000, the SAS failed
// at 7500 and cleared at 8000, a new sea at 8500 (prepared off the window, at
// tick 50, as the IOS's thread does; its change is over by 9700) (each
// numbered tick / 500 - 2).
class Arming final : public rt::Task {
 public:
  Arming(rt::Task* inner, tasks::Simulation& sim) : inner_(inner), sim_(sim), ios_(sim.instructor()) {}
  void step(const rt::TickContext& ctx) noexcept override {
    if (ctx.tick == 50) offered_ = sim_.offer_sea(kSeaHs, kSeaTp, 0.0, 15);
    if (ctx.tick == 100) rt::alloc_counter::arm();
    namespace cmd = tasks::cmd;
    const auto give = [&](tasks::IosPayload what) {
      tasks::IosCommand c;
      c.seq = static_cast<std::uint32_t>(ctx.tick / 500 - 2);
      c.what = what;
      ios_.commands.push(c);
    };
    using tasks::Failure;
    switch (ctx.tick) {
      case 2000: give(cmd::Freeze{}); break;
      case 3000: give(cmd::Run{}); break;
      case 4000: give(cmd::Wind{270.0, 25.0}); break;
      case 4500: give(cmd::Ship{14.0, 10.0}); break;
      case 5000: give(cmd::Autopilot{false}); break;
      case 5500: give(cmd::Autopilot{true}); break;
      case 6000: give(cmd::Afcs{tasks::kAfcsSas | tasks::kAfcsAttitude}); break;
      case 6500: give(cmd::Fail{Failure::kEngine, true, 1}); break;
      case 7000: give(cmd::Fail{Failure::kEngine, false, 1}); break;
      case 7500: give(cmd::Fail{Failure::kSas, true, 0}); break;
      case 8000: give(cmd::Fail{Failure::kSas, false, 0}); break;
      case 8500: {
        tasks::IosCommand c;
        c.seq = 15;
        c.what = cmd::Sea{kSeaHs, kSeaTp, 0.0, 2.0};  // a 2 s fade
        ios_.commands.push(c);
        break;
      }
      default: break;
    }
    inner_->step(ctx);
    if (ctx.tick == 10'100) rt::alloc_counter::disarm();
  }

  static constexpr double kSeaHs = 5.0, kSeaTp = 12.4;  // SS6
  std::string offered_ = "not yet";

 private:
  rt::Task* inner_;
  tasks::Simulation& sim_;
  tasks::InstructorLink& ios_;
};
}  // namespace

namespace {
// The default scenario as `hsim run` flies it: the visual output on, and the
// frigate's airwake (its table and turbulence read at every part of the
// aircraft each evaluation).
tasks::SimSetup periodic_path_setup() {
  tasks::SimSetup s = test::default_setup();
  s.visual_link.destinations.push_back({hal::VisualProtocol::kHsimVisual, "127.0.0.1", 5699});
  s.airwake = std::make_shared<const config::AirwakeFile>(
      config::load_airwake(config::ship_airwake_path(s.scenario.resolve(s.scenario.ship_file))));
  return s;
}

// 10,200 ticks of the executive on the virtual clock; the counter is armed
// from tick 100 to 10,100 (inside the dynamics task, so every task of those
// ticks runs inside the window).
std::uint64_t allocations_over_10000_ticks(tasks::Simulation& sim, std::size_t& table_size) {
  Arming arming(test::dynamics_task(sim), sim);
  rt::alloc_counter::reset();
  table_size = test::run_schedule(sim, 10'200, &arming);
  rt::alloc_counter::disarm();
  EXPECT_EQ(arming.offered_, "");
  // The commands were applied: frozen from 2016 to 3016, the SAS's repair last.
  EXPECT_EQ(sim.instructor().clock.frozen_ticks(10'200), 1000u);
  tasks::SimState s;
  sim.state().read(s);
  EXPECT_EQ(s.ios_seq, 15u);
  EXPECT_FALSE(s.failures.any());
  EXPECT_EQ(s.sea.hs_m, Arming::kSeaHs) << "the sea changed inside the window";
  EXPECT_EQ(s.sea_change_progress, -1.0) << "and its change is over";
  return rt::alloc_counter::allocations();
}
}  // namespace

TEST(SimulationPeriodicPath, TenThousandTicksOfTheWholeSimulationAllocateNothing) {
  const tasks::SimSetup s = periodic_path_setup();
  tasks::Simulation sim(s);
  std::size_t n = 0;
  EXPECT_EQ(allocations_over_10000_ticks(sim, n), 0u) << "operator new on the simulation's periodic path";
  EXPECT_EQ(n, 4u);  // dynamics, sas, visual, autopilot
}

TEST(SimulationPeriodicPath, MotionAndLoadingTasksAllocateNothing) {
  // Both rig tasks with their UDP links open on loopback (nobody listening:
  // sends fail and are counted, polls find nothing). 26 s of simulated time
  // take the platform through Standby, Engaging (5 s) and Engaged, and with
  // the IOS's freeze through a park and an engage again.
  tasks::SimSetup s = periodic_path_setup();
  s.motion = config::MotionConfig{};
  s.motion->output.port = 5698;
  s.loading = config::LoadingConfig{};
  s.loading->link.port = 5697;
  s.rig_links = true;
  tasks::Simulation sim(s);
  std::size_t n = 0;
  EXPECT_EQ(allocations_over_10000_ticks(sim, n), 0u) << "operator new on the rig tasks' periodic path";
  EXPECT_EQ(n, 6u);  // + motion, loading
  ASSERT_NE(sim.motion_report(), nullptr);
  tasks::MotionReport m;
  ASSERT_NE(sim.motion_report()->read(m), 0u);
  EXPECT_EQ(m.state, motion::SafetyState::kEngaged);
  // Engaged from about 6 s, parked by the freeze (5.2 to 7.8 s) and engaged again (5 s).
  EXPECT_GT(m.engaged_s, 12.0);
  EXPECT_GT(m.frames_sent + m.send_errors, 0u);
  EXPECT_EQ(m.watchdog_parks, 0u) << "the dynamics publishes every tick: the watchdog must not trip";
  tasks::LoadingReport l;
  ASSERT_NE(sim.loading_report()->read(l), 0u);
  EXPECT_GT(l.commands_sent + l.send_errors, 0u);
  EXPECT_FALSE(l.link_fresh);
  hal::InceptorSample in;
  ASSERT_NE(sim.loader_inceptor()->read(in), 0u);
  EXPECT_EQ(in.axes[0].state, hal::ChannelState::kWaiting) << "no report from a loader yet";
}

namespace {
// Forwards to the dynamics task until `last_tick`, then stops publishing
// (a dynamics task that hangs, as far as the motion task can tell).
class StopsAt final : public rt::Task {
 public:
  StopsAt(rt::Task* inner, std::uint64_t last_tick) : inner_(inner), last_(last_tick) {}
  void step(const rt::TickContext& ctx) noexcept override {
    if (ctx.tick <= last_) inner_->step(ctx);
  }

 private:
  rt::Task* inner_;
  std::uint64_t last_;
};
}  // namespace

TEST(SimulationMotionTask, ParksWhenNoFreshStateArrivesFor100ms) {
  // Engaged after 5 s; the state stops at tick 4000 (10.4 s). The input
  // watchdog must start the park once the newest state is 100 ms old: at
  // most one motion period (5.2 ms) later, never earlier.
  tasks::SimSetup s = periodic_path_setup();
  s.visual_link.destinations.clear();
  s.motion = config::MotionConfig{};
  tasks::Simulation sim(s);
  StopsAt frozen(test::dynamics_task(sim), 4000);
  test::run_schedule(sim, 6000, &frozen);
  tasks::MotionReport m;
  ASSERT_NE(sim.motion_report()->read(m), 0u);
  const double period_s = 2 * s.dt_s;
  EXPECT_EQ(m.watchdog_parks, 1u);
  EXPECT_EQ(m.park_reason, motion::ParkReason::kWatchdog);
  EXPECT_EQ(m.state, motion::SafetyState::kStandby) << "parked (3 s) and back in Standby";
  EXPECT_NEAR(m.last_fresh_s, 4000 * s.dt_s, period_s);
  const double waited_s = m.watchdog_park_s - m.last_fresh_s;
  EXPECT_GE(waited_s, 0.100 - 1e-9);
  EXPECT_LE(waited_s, 0.100 + period_s + 1e-9);
  EXPECT_GT(m.engaged_s, 4.0);
  std::printf("state stopped at %.4f s; watchdog park %.1f ms after the last fresh state\n", m.last_fresh_s,
              waited_s * 1e3);
}

TEST(SimulationLoadingTask, AfcsParallelTrimIsTheLoaderSpringCentre) {
  // Back-driven sticks: the AFCS parallel-trim actuator positions (normalised)
  // are sent as the loader's spring centre, linear over each axis's travel
  // (default loader: cyclic pitch +-0.12 m, roll +-0.10 m, collective
  // 0..0.25 m, pedals +-0.09 m). The run ends on an even tick, so the
  // dynamics step of that tick read the same AFCS output as the last
  // loading step (both after the SAS of the odd tick before).
  tasks::SimSetup s = periodic_path_setup();
  s.visual_link.destinations.clear();
  s.afcs.backdriven_sticks = true;
  s.loading = config::LoadingConfig{};
  tasks::Simulation sim(s);
  test::run_schedule(sim, 2001);
  tasks::LoadingReport l;
  ASSERT_NE(sim.loading_report()->read(l), 0u);
  tasks::SimState st;
  ASSERT_NE(sim.state().read(st), 0u);
  EXPECT_EQ(st.tick, 2000u);
  const std::array<double, 4> lo{-0.12, -0.10, 0.0, -0.09}, hi{0.12, 0.10, 0.25, 0.09}, nmin{-1.0, -1.0, 0.0, -1.0};
  for (std::size_t i = 0; i < 4; ++i) {
    const double u = (st.afcs_trim[i] - nmin[i]) / (1.0 - nmin[i]);
    EXPECT_NEAR(l.trim_command_m[i], lo[i] + u * (hi[i] - lo[i]), 1e-12) << "axis " << i;
  }
  // Not a trivial centre: the collective trim holds the hover-ish collective.
  EXPECT_GT(l.trim_command_m[2], 0.05);
  EXPECT_FALSE(l.link_open);
  EXPECT_EQ(l.commands_sent, 0u) << "virtual clock: no link";
}
