// The periodic path allocates nothing: operator new is counted, in every
// thread, over 10,000 steady-state ticks of the full simulator task table,
// on the virtual clock and on the real clock with SCHED_FIFO threads. The
// window opens and closes inside the highest-priority job (ticks 100 and
// 10,100), so start-up and shutdown are outside it. 0 expected.
#include <gtest/gtest.h>

#include <array>
#include <vector>

#include "rt/alloc_counter.hpp"
#include "rt/executive.hpp"
#include "rt/latest.hpp"
#include "rt/ring.hpp"
#include "tasks/schedule.hpp"

namespace {
constexpr std::uint64_t kOpen = 100;
constexpr std::uint64_t kClose = kOpen + 10'000;

struct State {
  std::uint64_t tick;
  double x[32];
};

// Synthetic jobs that use the channels the way the simulator does.
struct Producer final : hsim::rt::Task {
  hsim::rt::Latest<State>* out = nullptr;
  hsim::rt::Ring<State, 64>* log = nullptr;
  void step(const hsim::rt::TickContext& ctx) noexcept override {
    if (ctx.tick == kOpen) hsim::rt::alloc_counter::arm();
    if (ctx.tick == kClose) hsim::rt::alloc_counter::disarm();
    State s{};
    s.tick = ctx.tick;
    for (double& v : s.x) v = static_cast<double>(ctx.tick);
    out->publish(s);
    log->push(s);
  }
};
struct Consumer final : hsim::rt::Task {
  const hsim::rt::Latest<State>* in = nullptr;
  hsim::rt::Ring<State, 64>* drain = nullptr;
  std::uint64_t last = 0;
  void step(const hsim::rt::TickContext&) noexcept override {
    State s{};
    if (in->read(s) != 0) last = s.tick;
    if (drain != nullptr) {
      while (drain->pop(s)) {
      }
    }
  }
};

struct Fixture {
  hsim::rt::Latest<State> state;
  hsim::rt::Ring<State, 64> ring;
  Producer dyn;
  Consumer sas, visual, autopilot;
  std::vector<hsim::rt::ScheduledTask> rows;
  Fixture() {
    dyn.out = &state;
    dyn.log = &ring;
    sas.in = visual.in = autopilot.in = &state;
    visual.drain = &ring;
    // The schedule's rows by id, read at compile time (this test links rt/ alone).
    using hsim::tasks::schedule_row;
    using hsim::tasks::TaskId;
    static constexpr std::array<hsim::rt::TaskSpec, 4> kSpecs{
        schedule_row(TaskId::kDynamics).spec, schedule_row(TaskId::kSas).spec, schedule_row(TaskId::kVisual).spec,
        schedule_row(TaskId::kAutopilot).spec};
    rows = {{kSpecs[0], &dyn}, {kSpecs[1], &sas}, {kSpecs[2], &visual}, {kSpecs[3], &autopilot}};
  }
};

void run_and_count(hsim::rt::ExecutiveOptions o) {
  Fixture f;
  hsim::rt::Executive ex(f.rows, o);
  hsim::rt::alloc_counter::reset();
  ASSERT_TRUE(ex.run(kClose + 10)) << ex.error();
  hsim::rt::alloc_counter::disarm();
  EXPECT_EQ(hsim::rt::alloc_counter::allocations(), 0u) << "operator new called on the periodic path";
  EXPECT_EQ(ex.stats(0).releases.load(), kClose + 10);
  EXPECT_GT(f.visual.last, kOpen);
}
}  // namespace

TEST(NoAllocation, CounterSeesAllocations) {
  // The hook is live: an allocation inside the window is counted.
  hsim::rt::alloc_counter::Scope scope;
  volatile std::size_t n = 3;  // keeps the compiler from eliding the allocation
  std::vector<int> v(n);
  v[0] = 1;
  EXPECT_EQ(scope.allocations(), 1u);
  EXPECT_EQ(v[0], 1);
}

TEST(NoAllocation, TenThousandVirtualTicksOfTheFullTable) {
  hsim::rt::ExecutiveOptions o;
  o.clock = hsim::rt::ClockKind::kVirtual;
  run_and_count(o);
}

TEST(NoAllocation, TenThousandRealClockTicksOfTheFullTable) {
  hsim::rt::ExecutiveOptions o;
  o.clock = hsim::rt::ClockKind::kReal;
  o.tick_ns = 250'000;  // 10,000 ticks in 2.5 s
  o.refuse_unschedulable = false;
  run_and_count(o);
}
