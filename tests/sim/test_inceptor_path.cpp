// The inceptor path of the whole simulation on the real clock: the sample the
// I/O thread publishes is what the dynamics step flies when the automatic
// pilot is off (an axis without input keeps the trim position), its input age
// is counted per source and at each sample's first read, and none of it
// allocates on the periodic path.
#include <gtest/gtest.h>

#include <cmath>

#include "config/aircraft_config.hpp"
#include "config/contact_config.hpp"
#include "config/scenario_config.hpp"
#include "config/ship_config.hpp"
#include "hal/inceptors/inceptor_sample.hpp"
#include "rt/alloc_counter.hpp"
#include "rt/executive.hpp"
#include "rt/latest.hpp"
#include "rt/time.hpp"
#include "sim_test_support.hpp"
#include "tasks/simulation.hpp"

namespace {
using namespace hsim;

// Publishes a new inceptor sample every 4 ticks (a 96 Hz device), received
// "now", before the dynamics step of the tick; opens and closes the
// allocation window around ticks 100..1400.
class Inceptor final : public rt::Task {
 public:
  Inceptor(rt::Task* dynamics, rt::Latest<hal::InceptorSample>& out) : dynamics_(dynamics), out_(out) {}
  void step(const rt::TickContext& ctx) noexcept override {
    if (ctx.tick == 100) rt::alloc_counter::arm();
    if (ctx.tick % 4 == 0) {
      hal::InceptorSample s;
      s.seq = ++seq_;
      s.t_kernel_ns = rt::monotonic_now();
      s.t_read_ns = s.t_kernel_ns;
      s.t_publish_ns = s.t_kernel_ns;
      hal::AxisChannel& x = s.axis(hal::Axis::kCyclicX);
      x.value = x_value;
      x.state = hal::ChannelState::kValid;
      x.device = 0;
      x.updates = static_cast<std::uint32_t>(seq_);
      x.t_kernel_ns = s.t_kernel_ns;
      s.axis(hal::Axis::kCyclicY).state = hal::ChannelState::kWaiting;
      s.axis(hal::Axis::kCollective).state = hal::ChannelState::kWaiting;
      s.axis(hal::Axis::kPedals).state = hal::ChannelState::kWaiting;
      out_.publish(s);
    }
    dynamics_->step(ctx);
    if (ctx.tick == 1400) rt::alloc_counter::disarm();
  }
  std::uint64_t published() const noexcept { return seq_; }
  float x_value = 0.0f;

 private:
  rt::Task* dynamics_;
  rt::Latest<hal::InceptorSample>& out_;
  std::uint64_t seq_ = 0;
};

}  // namespace

TEST(SimulationInceptors, TheSampleFliesAndItsAgeIsCountedWithoutAllocation) {
  tasks::SimSetup s = test::default_setup();
  s.scenario.autopilot = false;
  rt::Latest<hal::InceptorSample> latest;
  s.inceptors = &latest;
  s.inceptor_sources = 1;
  tasks::Simulation sim(s);
  Inceptor inceptor(test::dynamics_task(sim), latest);
  // 2 % of travel forward of the trim position: a small, visible input.
  inceptor.x_value = static_cast<float>(sim.trim().pilot.long_cyclic + 0.02);
  rt::alloc_counter::reset();
  test::run_schedule(sim, 1500, &inceptor, rt::ClockKind::kReal);
  rt::alloc_counter::disarm();
  EXPECT_EQ(rt::alloc_counter::allocations(), 0u) << "operator new on the inceptor path";

  tasks::SimState st;
  ASSERT_NE(sim.state().read(st), 0u);
  // The valid axis is flown as sampled (float to double exactly); the
  // waiting ones stay at the trim position.
  EXPECT_EQ(st.pilot_stick[0], static_cast<double>(inceptor.x_value));
  EXPECT_EQ(st.pilot_stick[1], sim.trim().pilot.lat_cyclic);
  EXPECT_EQ(st.pilot_stick[2], sim.trim().pilot.collective);
  EXPECT_EQ(st.pilot_stick[3], sim.trim().pilot.pedal);
  EXPECT_EQ(st.inceptor_seq, inceptor.published());
  EXPECT_GT(st.inceptor_rx_ns, 0);
  EXPECT_LE(st.inceptor_rx_ns, st.inceptor_read_ns);

  // Every step counts the age of source 0 (1500 steps); every new sample
  // (375) counts once at its first read. Ages are never negative: the
  // sample is published before the step reads it, on the same clock.
  ASSERT_NE(sim.input_age(), nullptr);
  ASSERT_EQ(sim.input_age()->devices(), 1u);
  const hal::InputAgeStats* a = sim.input_age()->device(0);
  ASSERT_NE(a, nullptr);
  EXPECT_EQ(a->count(), 1500u);
  EXPECT_EQ(a->negative(), 0u);
  const hal::InputAgeStats* f = &sim.input_age()->first_read();
  EXPECT_EQ(f->count(), inceptor.published());
  EXPECT_EQ(f->negative(), 0u);
  // Sim time of a monotonic instant: the release of tick k is t0 + k dt.
  EXPECT_TRUE(std::isfinite(sim.sim_time_of(st.inceptor_read_ns)));
  EXPECT_GE(sim.sim_time_of(st.inceptor_read_ns), st.t_s - s.dt_s - 1e-6);
}

namespace {
// A human's cyclic (device 0) resting at `rest` until `move_tick`, then
// `rest + step`; a script (device 1) that swings the lateral cyclic the
// whole time; optionally the AFCS-disengage button at `button_tick`. Records
// the state after every dynamics step.
class Takeover final : public rt::Task {
 public:
  Takeover(rt::Task* dynamics, rt::Latest<hal::InceptorSample>& out, const tasks::Simulation& sim)
      : dynamics_(dynamics), out_(out), sim_(sim) {
    states.reserve(4000);
  }
  void step(const rt::TickContext& ctx) noexcept override {
    hal::InceptorSample s;
    s.seq = ++seq_;
    hal::AxisChannel& x = s.axis(hal::Axis::kCyclicX);
    x.value = ctx.tick >= move_tick ? rest + step_size : rest;
    x.state = hal::ChannelState::kValid;
    x.device = 0;
    hal::AxisChannel& y = s.axis(hal::Axis::kCyclicY);
    y.value = (ctx.tick / 50) % 2 == 0 ? -0.8f : 0.8f;
    y.state = hal::ChannelState::kValid;
    y.device = 1;
    s.axis(hal::Axis::kCollective).state = hal::ChannelState::kWaiting;
    s.axis(hal::Axis::kPedals).state = hal::ChannelState::kWaiting;
    s.buttons_state = hal::ChannelState::kValid;
    if (ctx.tick >= button_tick) s.buttons = hal::button_bit(hal::Button::kAfcsDisengage);
    out_.publish(s);
    dynamics_->step(ctx);
    tasks::SimState st;
    sim_.state().read(st);
    states.push_back(st);
  }
  float rest = 0.0f;
  float step_size = 0.0f;
  std::uint64_t move_tick = ~0ULL;
  std::uint64_t button_tick = ~0ULL;
  std::vector<tasks::SimState> states;

 private:
  rt::Task* dynamics_;
  rt::Latest<hal::InceptorSample>& out_;
  const tasks::Simulation& sim_;
  std::uint64_t seq_ = 0;
};

tasks::SimSetup takeover_setup(rt::Latest<hal::InceptorSample>& latest) {
  tasks::SimSetup s = test::default_setup();
  s.inceptors = &latest;
  s.inceptor_sources = 2;
  s.human_sources = 1U << 0;  // device 0 is a human's stick, device 1 a script
  return s;
}
}  // namespace

TEST(SimulationTakeover, AHumanMovingTheStickTakesOverWithoutAStep) {
  rt::Latest<hal::InceptorSample> latest;
  const tasks::SimSetup s = takeover_setup(latest);
  ASSERT_TRUE(s.scenario.autopilot);
  tasks::Simulation sim(s);
  Takeover w(test::dynamics_task(sim), latest, sim);
  w.rest = 0.05f;
  w.step_size = 0.25f;  // 12.5 % of the cyclic's travel (-1..1): over the 10 % threshold
  w.move_tick = 1500;
  test::run_schedule(sim, 3000, &w, rt::ClockKind::kVirtual, true);
  ASSERT_EQ(w.states.size(), 3000u);

  // The script swinging the lateral cyclic by 80 % never took over; the
  // automatic pilot flew until the human moved.
  for (std::size_t k = 0; k < w.move_tick; ++k) ASSERT_FALSE(w.states[k].human_in_control) << "tick " << k;
  for (std::size_t k = w.move_tick; k < w.states.size(); ++k) ASSERT_TRUE(w.states[k].human_in_control) << "tick " << k;
  const tasks::MissionStatus m = sim.mission();
  ASSERT_TRUE(m.taken_over);
  EXPECT_EQ(m.takeover_axis, static_cast<int>(hal::Axis::kCyclicX));
  EXPECT_NEAR(m.takeover_time_s, static_cast<double>(w.move_tick) * s.dt_s, 1e-9);

  // No step at the takeover: the automatic pilot's offset fades over 1 s
  // (385 ticks), so the stick moves at most offset / 385 per tick beyond the
  // human's own motion; the human's stick is then flown exactly.
  const tasks::SimState& before = w.states[w.move_tick - 1];
  const tasks::SimState& at = w.states[w.move_tick];
  const double offset = before.pilot_stick[0] - static_cast<double>(w.rest + w.step_size);
  const double fade_ticks = s.takeover_fade_s / s.dt_s;
  EXPECT_LE(std::abs(at.pilot_stick[0] - before.pilot_stick[0]), std::abs(offset) / fade_ticks + 1e-9);
  for (std::size_t a = 1; a < 4; ++a) EXPECT_NEAR(at.pilot_stick[a], before.pilot_stick[a], 1e-12) << "axis " << a;
  double worst = 0.0;
  for (std::size_t k = w.move_tick + 1; k < w.move_tick + 385; ++k) {
    worst = std::max(worst, std::abs(w.states[k].pilot_stick[0] - w.states[k - 1].pilot_stick[0]));
  }
  EXPECT_LE(worst, std::abs(offset) / fade_ticks + 1e-9);
  const tasks::SimState& late = w.states.back();
  EXPECT_EQ(late.pilot_stick[0], static_cast<double>(w.rest + w.step_size));
  // The axes no human drives stay where the automatic pilot left them.
  EXPECT_EQ(late.pilot_stick[2], before.pilot_stick[2]);
  EXPECT_EQ(late.pilot_stick[3], before.pilot_stick[3]);
  EXPECT_EQ(late.pilot_stick[1], before.pilot_stick[1]) << "the script's axis is not the human's";
}

TEST(SimulationTakeover, TheAfcsDisengageButtonTakesOver) {
  rt::Latest<hal::InceptorSample> latest;
  const tasks::SimSetup s = takeover_setup(latest);
  tasks::Simulation sim(s);
  Takeover w(test::dynamics_task(sim), latest, sim);
  w.rest = 0.0f;
  w.button_tick = 800;
  test::run_schedule(sim, 1200, &w, rt::ClockKind::kVirtual, true);
  const tasks::MissionStatus m = sim.mission();
  ASSERT_TRUE(m.taken_over);
  EXPECT_EQ(m.takeover_axis, -1);
  EXPECT_NEAR(m.takeover_time_s, 800 * s.dt_s, 1e-9);
  EXPECT_FALSE(w.states[799].human_in_control);
  EXPECT_TRUE(w.states[800].human_in_control);
}

TEST(SimulationTakeover, NoHumanSourceNoTakeover) {
  rt::Latest<hal::InceptorSample> latest;
  tasks::SimSetup s = takeover_setup(latest);
  s.human_sources = 0;  // both devices are scripts
  tasks::Simulation sim(s);
  Takeover w(test::dynamics_task(sim), latest, sim);
  w.step_size = 0.9f;
  w.move_tick = 300;
  test::run_schedule(sim, 1000, &w, rt::ClockKind::kVirtual, true);
  EXPECT_FALSE(sim.mission().taken_over);
  EXPECT_FALSE(w.states.back().human_in_control);
}
