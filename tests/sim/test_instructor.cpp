// The instructor's commands inside the simulation (tasks/instructor.hpp):
// the freeze clock on its own, and a whole simulation frozen, resumed and
// given a new wind through the command ring, on the virtual clock.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <vector>

#include "mission/ship_relative.hpp"
#include "sim_test_support.hpp"
#include "tasks/instructor.hpp"
#include "tasks/simulation.hpp"

namespace hsim {
namespace {

using tasks::SimClock;

TEST(SimClock, RunsUntilAFreezeIsPlannedThenHoldsTheSimulatedTick) {
  SimClock c;
  EXPECT_FALSE(c.at(0).frozen);
  EXPECT_EQ(c.at(1234).sim_tick, 1234u);
  bool changed = false;
  // Decided at tick 5: the first multiple of 8 at or after 5 + 16 = 21 is 24.
  EXPECT_EQ(c.plan(true, 5, &changed), 24u);
  EXPECT_TRUE(changed);
  EXPECT_TRUE(c.planned_frozen());
  EXPECT_FALSE(c.at(23).frozen);
  EXPECT_EQ(c.at(23).sim_tick, 23u);
  EXPECT_TRUE(c.at(24).frozen);
  EXPECT_EQ(c.at(24).sim_tick, 24u);
  EXPECT_EQ(c.at(100).sim_tick, 24u);
  // A second freeze changes nothing.
  EXPECT_EQ(c.plan(true, 30, &changed), 24u);
  EXPECT_FALSE(changed);
  // Run, decided at 100: from 120 (116 rounded up to a multiple of 8).
  EXPECT_EQ(c.plan(false, 100, &changed), 120u);
  EXPECT_TRUE(changed);
  EXPECT_TRUE(c.at(119).frozen);
  EXPECT_FALSE(c.at(120).frozen);
  EXPECT_EQ(c.at(120).sim_tick, 24u);
  EXPECT_EQ(c.at(121).sim_tick, 25u);
  EXPECT_EQ(c.frozen_ticks(130), 96u);
  EXPECT_EQ(c.frozen_ticks(20), 0u);
  // A task behind the dynamics task still sees its own tick's phase.
  EXPECT_EQ(c.at(22).sim_tick, 22u);
}

TEST(SimClock, KeepsEveryModelTaskOnItsPhase) {
  // Freezes and runs in quick succession: the boundaries stay multiples of
  // kPhase, at least kLead ahead, strictly increasing; the simulated tick is
  // the executive tick modulo 8 wherever it runs.
  SimClock c;
  std::uint64_t last = 0;
  for (std::uint64_t k = 3, i = 0; i < 14; ++i, k += 7) {  // fewer than the boundaries kept (16)
    const std::uint64_t b = c.plan(i % 2 == 0, k, nullptr);
    EXPECT_EQ(b % SimClock::kPhase, 0u);
    EXPECT_GE(b, k + SimClock::kLead);
    EXPECT_GT(b, last);
    last = b;
  }
  std::uint64_t frozen = 0;
  for (std::uint64_t k = 0; k < last + 100; ++k) {
    const SimClock::Phase p = c.at(k);
    if (p.frozen) {
      ++frozen;
      continue;
    }
    EXPECT_EQ(p.sim_tick % 8, k % 8) << "tick " << k;
    EXPECT_EQ(p.sim_tick, k - frozen) << "tick " << k;
  }
}

// Pushes IOS commands into the ring at given ticks (the test is the IOS),
// then steps the dynamics task, and keeps what it published.
class Instructor final : public rt::Task {
 public:
  struct At {
    std::uint64_t tick;
    tasks::IosCommand command;
  };
  Instructor(tasks::Simulation& sim, std::vector<At> plan)
      : sim_(sim), inner_(test::dynamics_task(sim)), plan_(std::move(plan)) {
    t_.reserve(20000);
  }
  void step(const rt::TickContext& ctx) noexcept override {
    for (const At& a : plan_) {
      if (a.tick == ctx.tick) sim_.instructor().commands.push(a.command);
    }
    inner_->step(ctx);
    tasks::SimState s;
    sim_.state().read(s);
    if (t_.size() < t_.capacity()) t_.push_back(s.t_s);
    last_ = s;
  }
  std::vector<double> t_;  // the newest state's time after each executive tick
  tasks::SimState last_;

 private:
  tasks::Simulation& sim_;
  rt::Task* inner_;
  std::vector<At> plan_;
};

namespace cmd = tasks::cmd;

tasks::IosCommand command(std::uint32_t seq, tasks::IosPayload what) {
  tasks::IosCommand c;
  c.seq = seq;
  c.what = what;
  return c;
}

TEST(SimulationFreeze, AFrozenAndResumedRunIsTheUnfrozenRunWithAPause) {
  // Freeze at tick 2000 (from 2016), run at 6000 (from 6016): 4000 ticks
  // frozen. After 10,000 executive ticks the simulation has flown 6000
  // ticks, and its state is that of an unfrozen run of 6000 ticks bit for
  // bit: every model task held and resumed on its phase.
  const tasks::SimSetup s = test::default_setup();
  tasks::Simulation frozen(s);
  Instructor ios(frozen, {{2000, command(1, cmd::Freeze{})}, {6000, command(2, cmd::Run{})}});
  test::run_schedule(frozen, 10000, &ios);
  tasks::Simulation plain(s);
  test::run_schedule(plain, 6000);
  tasks::SimState a, b;
  frozen.state().read(a);
  plain.state().read(b);
  const double dt = s.dt_s;
  EXPECT_DOUBLE_EQ(a.t_s, 6000 * dt);
  EXPECT_EQ(frozen.instructor().clock.frozen_ticks(10000), 4000u);
  // The state does not move from the boundary to the resume.
  EXPECT_DOUBLE_EQ(ios.t_[2015], 2016 * dt);
  EXPECT_DOUBLE_EQ(ios.t_[6015], 2016 * dt);
  EXPECT_DOUBLE_EQ(ios.t_[6016], 2017 * dt);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(a.pos_ned_m[i], b.pos_ned_m[i]) << i;
    EXPECT_EQ(a.vel_ned_mps[i], b.vel_ned_mps[i]) << i;
    EXPECT_EQ(a.rel_pos_m[i], b.rel_pos_m[i]) << i;
    EXPECT_EQ(a.ship_pos_ned_m[i], b.ship_pos_ned_m[i]) << i;
  }
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(a.q_wb[i], b.q_wb[i]) << i;
    EXPECT_EQ(a.controls[i], b.controls[i]) << i;
  }
  EXPECT_EQ(a.pilot_phase, b.pilot_phase);
  EXPECT_EQ(a.ios_seq, 2u);
  // Both commands are on record, with the boundary each acts from.
  tasks::IosApplied r;
  ASSERT_TRUE(frozen.instructor().applied.pop(r));
  EXPECT_EQ(r.command.kind(), tasks::IosCommandKind::kFreeze);
  EXPECT_EQ(r.tick, 2000u);
  EXPECT_EQ(r.effective_tick, 2016u);
  EXPECT_DOUBLE_EQ(r.t_s, 2000 * dt);
  ASSERT_TRUE(frozen.instructor().applied.pop(r));
  EXPECT_EQ(r.command.kind(), tasks::IosCommandKind::kRun);
  EXPECT_EQ(r.effective_tick, 6016u);
  EXPECT_DOUBLE_EQ(r.t_s, 2016 * dt) << "applied while frozen: the simulated time stands at the boundary";
  EXPECT_FALSE(frozen.instructor().applied.pop(r));
}

TEST(SimulationFreeze, TheMotionPlatformParksOnFreezeAndEngagesAgainOnRun) {
  // Engaged by 10 s (5 s engage); frozen from tick 4016 (10.4 s) for 4000
  // ticks (10.4 s): the platform parks for the pause (not the watchdog, though
  // no new state arrives), waits in Standby, and engages again after the run.
  tasks::SimSetup s = test::default_setup();
  s.motion = config::MotionConfig{};
  tasks::Simulation sim(s);
  struct Watch final : rt::Task {
    Instructor& ios;
    tasks::Simulation& sim;
    std::vector<motion::SafetyState> states;
    Watch(Instructor& i, tasks::Simulation& sm) : ios(i), sim(sm) { states.reserve(20000); }
    void step(const rt::TickContext& ctx) noexcept override {
      ios.step(ctx);
      tasks::MotionReport m;
      sim.motion_report()->read(m);
      states.push_back(m.state);
    }
  };
  Instructor ios(sim, {{4000, command(1, cmd::Freeze{})}, {8000, command(2, cmd::Run{})}});
  Watch w(ios, sim);
  test::run_schedule(sim, 15000, &w);
  using motion::SafetyState;
  EXPECT_EQ(w.states[4000], SafetyState::kEngaged);
  EXPECT_EQ(w.states[4030], SafetyState::kParking) << "the park starts at the freeze's boundary";
  EXPECT_EQ(w.states[7990], SafetyState::kStandby) << "parked, waiting while frozen";
  EXPECT_EQ(w.states[8040], SafetyState::kEngaging) << "engaged again after the run";
  EXPECT_EQ(w.states.back(), SafetyState::kEngaged);
  tasks::MotionReport m;
  sim.motion_report()->read(m);
  EXPECT_EQ(m.watchdog_parks, 0u) << "a freeze is a pause, not a lost simulation";
}

TEST(SimulationWind, AnInstructorsWindIsReachedAtOneMetrePerSecondPerSecond) {
  // The default scenario's wind, then 30 kt from 090 at tick 1000: the wind
  // the step flies moves by 1 m/s per second of simulated time towards it,
  // never faster, and reaches it.
  const tasks::SimSetup s = test::default_setup();
  tasks::Simulation sim(s);
  struct Winds final : rt::Task {
    Instructor& ios;
    tasks::Simulation& sim;
    std::vector<frames::Vec3> w;
    Winds(Instructor& i, tasks::Simulation& sm) : ios(i), sim(sm) { w.reserve(20000); }
    void step(const rt::TickContext& ctx) noexcept override {
      ios.step(ctx);
      w.emplace_back(ios.last_.wind_ned_mps[0], ios.last_.wind_ned_mps[1], ios.last_.wind_ned_mps[2]);
    }
  };
  Instructor ios(sim, {{1000, command(1, cmd::Wind{90.0, 30.0})}});
  Winds w(ios, sim);
  test::run_schedule(sim, 12000, &w);
  const frames::Vec3 before = mission::wind_ned_mps(s.scenario.wind_from_deg, s.scenario.wind_speed_kt);
  const frames::Vec3 target = mission::wind_ned_mps(90.0, 30.0);
  EXPECT_LT((w.w[999] - before).norm(), 1e-12);
  double worst_rate = 0.0;
  for (std::size_t k = 1; k < w.w.size(); ++k) worst_rate = std::max(worst_rate, (w.w[k] - w.w[k - 1]).norm() / s.dt_s);
  EXPECT_LE(worst_rate, 1.0 + 1e-9);
  EXPECT_GT(worst_rate, 0.999);
  const double need_s = (target - before).norm();  // at 1 m/s^2
  const auto reached = static_cast<std::size_t>(1000 + std::ceil(need_s / s.dt_s) + 2);
  ASSERT_LT(reached, w.w.size());
  EXPECT_LT((w.w[reached] - target).norm(), 1e-9);
  EXPECT_GT((w.w[reached - 20] - target).norm(), 0.01) << "not a jump";
  EXPECT_EQ(ios.last_.ios_seq, 1u);
}

// What the IOS does for a reset or a reposition: trim, publish, queue.
using test::Hooked;

void queue_restart(tasks::Simulation& sim, const tasks::Simulation::RestartRequest& rq, std::uint32_t seq) {
  tasks::Restart r;
  const std::string err = sim.prepare_restart(rq, r);
  ASSERT_EQ(err, "");
  r.seq = seq;
  sim.instructor().restart.publish(r);
  sim.instructor().commands.push(command(seq, cmd::Restart{}));
}

TEST(SimulationRestart, ARepositionPutsTheAircraftHoveringOverThePointAndThePilotFliesOn) {
  // At tick 4000 (10.4 s, on the approach), a reposition 80 m aft and 30 m
  // to port of the spot, 25 m over the deck: from the boundary (4016) the
  // aircraft is there, at the ship's speed; the automatic pilot and the AFCS
  // start again from the new trim and fly on (no crash, no wave-off) for the
  // next 20 s.
  const tasks::SimSetup setup = test::default_setup();
  tasks::Simulation sim(setup);
  tasks::Simulation::RestartRequest rq;
  rq.rel_x_m = -80.0;
  rq.rel_y_m = -30.0;
  rq.height_m = 25.0;
  Hooked h(sim, [&](std::uint64_t k) {
    if (k == 4000) queue_restart(sim, rq, 1);
  });
  test::run_schedule(sim, 4016 + 7700, &h);
  const tasks::SimState& before = h.states[4015];
  const tasks::SimState& at = h.states[4016];
  EXPECT_GT(std::hypot(before.rel_pos_m[0] - rq.rel_x_m, before.rel_pos_m[1] - rq.rel_y_m), 20.0) << "it was elsewhere";
  // Placed over the calm-water ship (what the automatic pilot flies by); the moving deck is near.
  EXPECT_NEAR(at.mean_rel_pos_m[0], rq.rel_x_m, 0.05);
  EXPECT_NEAR(at.mean_rel_pos_m[1], rq.rel_y_m, 0.05);
  EXPECT_NEAR(at.wheel_height_over_mean_deck_m, rq.height_m, 0.3)
      << "the attitude moves the lowest wheel by centimetres";
  EXPECT_NEAR(at.rel_pos_m[0], rq.rel_x_m, 2.0);
  EXPECT_NEAR(at.rel_pos_m[1], rq.rel_y_m, 2.0);
  EXPECT_NEAR(at.wheel_height_over_deck_m, rq.height_m, 2.0) << "the deck heaves";
  EXPECT_NEAR(at.t_s, 4017 * setup.dt_s, 1e-12) << "a restart does not move the clock";
  EXPECT_LT(std::hypot(at.mean_rel_vel_mps[0], at.mean_rel_vel_mps[1]), 0.5) << "hovering at the ship's speed";
  double lowest = 1e9;
  for (std::size_t k = 4016; k < h.states.size(); ++k) {
    ASSERT_EQ(h.states[k].heli_status, 0) << "tick " << k;
    lowest = std::min(lowest, h.states[k].wheel_height_over_deck_m);
  }
  EXPECT_GT(lowest, 2.0) << "the automatic pilot flies on from there";
  const tasks::MissionStatus m = sim.mission();
  EXPECT_EQ(m.result, mission::MissionResult::kInProgress) << m.reason;
}

TEST(SimulationRestart, AResetWhileFrozenShowsTheStartAndFliesFromItOnRun) {
  // Frozen at 2000 (from 2016); a reset at 3000 (from 3016): the frozen
  // state is moved back to the scenario's start relative to the ship, the
  // clock stays; run at 4000 (from 4016): the simulation flies from the start
  // as the first time, in the ship's new place.
  const tasks::SimSetup setup = test::default_setup();
  tasks::Simulation sim(setup);
  tasks::Simulation::RestartRequest rq;
  rq.to_start = true;
  Hooked h(sim, [&](std::uint64_t k) {
    if (k == 2000) sim.instructor().commands.push(command(1, cmd::Freeze{}));
    if (k == 3000) queue_restart(sim, rq, 2);
    if (k == 4000) sim.instructor().commands.push(command(3, cmd::Run{}));
  });
  test::run_schedule(sim, 6000, &h);
  const tasks::SimState& frozen_moved = h.states[3100];
  EXPECT_EQ(frozen_moved.t_s, h.states[2500].t_s) << "frozen";
  // At the scenario's start point over the calm-water ship (the lowest wheel placed at its body
  // height: the trimmed attitude moves it by centimetres).
  EXPECT_NEAR(frozen_moved.mean_rel_pos_m[0], setup.scenario.start_x_m, 0.05);
  EXPECT_NEAR(frozen_moved.mean_rel_pos_m[1], setup.scenario.start_y_m, 0.05);
  EXPECT_NEAR(frozen_moved.wheel_height_over_mean_deck_m, setup.scenario.start_height_m, 0.3);
  EXPECT_GT(std::hypot(h.states[2500].mean_rel_pos_m[0] - setup.scenario.start_x_m,
                       h.states[2500].mean_rel_pos_m[1] - setup.scenario.start_y_m),
            10.0)
      << "it had flown on";
  EXPECT_EQ(frozen_moved.ios_seq, 2u);
  // Flying again from the start: the path relative to the calm-water ship (what the automatic
  // pilot flies by) is the first time's, within the first start's offset (placed on the deck as
  // it heaved at time zero: under a metre) and the other sea under it.
  double worst = 0.0;
  for (std::size_t k = 0; k < 1900; k += 10) {
    const tasks::SimState& a = h.states[k];
    const tasks::SimState& b = h.states[4016 + k];
    for (int i = 0; i < 3; ++i) worst = std::max(worst, std::abs(a.mean_rel_pos_m[i] - b.mean_rel_pos_m[i]));
  }
  std::printf("from the start again: at most %.2f m from the first time's path over 5 s\n", worst);
  EXPECT_LT(worst, 1.0);
}

TEST(SimulationInstructor, ShipAutopilotAndAfcsCommandsReachTheirTasks) {
  // Ship: 18 kt, 30 deg to starboard of its heading: the ship turns and
  // accelerates towards them. Autopilot dropped at 1000: the cockpit has no
  // inceptor, so the sticks hold where the automatic pilot left them, and
  // engaged again at 3000. AFCS modes from the IOS at 5000.
  const tasks::SimSetup setup = test::default_setup();
  tasks::Simulation sim(setup);
  const double heading0 = setup.scenario.ship_heading_deg;
  Hooked h(sim, [&](std::uint64_t k) {
    auto& q = sim.instructor().commands;
    if (k == 100) q.push(command(1, cmd::Ship{18.0, std::fmod(heading0 + 30.0, 360.0)}));
    if (k == 1000) q.push(command(2, cmd::Autopilot{false}));
    if (k == 3000) q.push(command(3, cmd::Autopilot{true}));
    if (k == 5000) q.push(command(4, cmd::Afcs{tasks::kAfcsSas | tasks::kAfcsAttitude}));
  });
  test::run_schedule(sim, 30000, &h);
  EXPECT_TRUE(h.states[999].autopilot_engaged);
  EXPECT_FALSE(h.states[1001].autopilot_engaged);
  EXPECT_TRUE(h.states[1001].human_in_control);
  for (std::size_t k = 1001; k < 3000; ++k) {
    for (int a = 0; a < 4; ++a) ASSERT_EQ(h.states[k].pilot_stick[a], h.states[1001].pilot_stick[a]) << "tick " << k;
  }
  EXPECT_TRUE(h.states[3001].autopilot_engaged);
  EXPECT_FALSE(h.states[3001].human_in_control);
  EXPECT_EQ(h.states[5001].afcs_modes, tasks::kAfcsSas | tasks::kAfcsAttitude | tasks::kAfcsSetByIos);
  const tasks::SimState& end = h.states.back();
  double turned = end.ship_heading_rad * 180.0 / M_PI - heading0;
  while (turned > 180.0) turned -= 360.0;
  while (turned < -180.0) turned += 360.0;
  std::printf("after 78 s: the ship at %.1f kt, turned %.1f deg\n", end.ship_speed_mps / 0.5144444, turned);
  EXPECT_GT(turned, 15.0) << "turning to starboard";
  EXPECT_GT(end.ship_speed_mps / 0.5144444, setup.scenario.ship_speed_kt + 2.0) << "accelerating";
}

TEST(SimulationSea, AnInstructorsSeaFadesInOneChangeAtATime) {
  // SS5 to SS7 over 10 s from tick 1000: the state reports the preparation,
  // then the fade, then the new sea; a second change is refused while the
  // first runs and accepted after it; the deck moves continuously throughout.
  const tasks::SimSetup setup = test::default_setup();
  tasks::Simulation sim(setup);
  ship::SeaParams ss7;
  ASSERT_TRUE(ship::SeaParams::from_sea_state(7, ss7));
  std::string refused, accepted_after;
  Hooked h(sim, [&](std::uint64_t k) {
    if (k == 1000) {
      ASSERT_EQ(sim.offer_sea(ss7.hs_m, ss7.tp_s, setup.sea.toward_deg, 1), "");
      tasks::IosCommand c = command(1, cmd::Sea{ss7.hs_m, ss7.tp_s, setup.sea.toward_deg, 10.0});
      sim.instructor().commands.push(c);
    }
    if (k == 2000) refused = sim.offer_sea(1.0, 8.0, 0.0, 2);
    if (k == 5999) accepted_after = sim.offer_sea(1.0, 8.0, 0.0, 3);
  });
  test::run_schedule(sim, 6000, &h);
  const auto& st = h.states;
  EXPECT_EQ(st[999].sea_change_progress, -1.0);
  EXPECT_DOUBLE_EQ(st[999].sea.hs_m, setup.sea.hs_m);
  EXPECT_EQ(st[1000].sea_change_progress, 0.0) << "preparing the incoming sea";
  EXPECT_DOUBLE_EQ(st[1000].sea_incoming.hs_m, ss7.hs_m);
  std::size_t began = 0, ended = 0;
  for (std::size_t k = 1000; k < st.size(); ++k) {
    if (began == 0 && st[k].sea_change_progress > 0.0) began = k;
    if (ended == 0 && st[k].sea_change_progress < 0.0) ended = k;
  }
  ASSERT_GT(began, 0u);
  ASSERT_GT(ended, began);
  const double dt = setup.dt_s;
  EXPECT_NEAR((static_cast<double>(ended) - static_cast<double>(began)) * dt, 10.0, 0.11);
  EXPECT_DOUBLE_EQ(st[ended].sea.hs_m, ss7.hs_m);
  EXPECT_DOUBLE_EQ(st[ended].sea.tp_s, ss7.tp_s);
  EXPECT_NE(refused, "") << "one change at a time";
  EXPECT_EQ(accepted_after, "") << "the slot is free again once the change is over";
  double worst_v = 0.0;
  for (std::size_t k = 1; k + 1 < st.size(); ++k) {
    for (int i = 0; i < 3; ++i) {
      const double v = (st[k + 1].spot_pos_ned_m[i] - st[k - 1].spot_pos_ned_m[i]) / (2.0 * dt);
      worst_v = std::max(worst_v, std::abs(v - st[k].spot_vel_ned_mps[i]));
    }
  }
  EXPECT_LT(worst_v, 1e-3) << "the deck never jumps";
  tasks::IosApplied r;
  ASSERT_TRUE(sim.instructor().applied.pop(r));
  EXPECT_EQ(r.command.kind(), tasks::IosCommandKind::kSea);
  EXPECT_TRUE(r.changed);
  EXPECT_EQ(r.tick, 1000u);
}

TEST(SimulationInstructor, AFrozenInceptorAxisHoldsAndAFailedEngineIsFlownWithout) {
  const tasks::SimSetup setup = test::default_setup();
  tasks::Simulation sim(setup);
  Hooked h(sim, [&](std::uint64_t k) {
    auto& q = sim.instructor().commands;
    const auto seq = static_cast<std::uint32_t>(k / 1000);
    if (k == 1000) q.push(command(seq, cmd::Fail{tasks::Failure::kInceptor, true, 2}));  // collective
    if (k == 3000) q.push(command(seq, cmd::Fail{tasks::Failure::kInceptor, false, 2}));
    if (k == 4000) q.push(command(seq, cmd::Fail{tasks::Failure::kEngine, true, 2}));  // engine 2
  });
  test::run_schedule(sim, 6000, &h);
  for (std::size_t k = 1001; k < 3000; ++k) ASSERT_EQ(h.states[k].pilot_stick[2], h.states[1001].pilot_stick[2]) << k;
  EXPECT_EQ(h.states[2000].failures.inceptor_axes, 1U << 2);
  EXPECT_EQ(h.states[3001].failures.inceptor_axes, 0U);
  bool moved = false;
  for (std::size_t k = 3001; k < 4000; ++k) moved |= h.states[k].pilot_stick[2] != h.states[3001].pilot_stick[2];
  EXPECT_TRUE(moved) << "the collective flies again once cleared";
  EXPECT_EQ(h.states[5999].failures.engines, 1U << 1);
}

}  // namespace
}  // namespace hsim
