// The virtual (lockstep) clock: tasks run in priority order per tick,
// deterministically, at their divisors and offsets.
#include <gtest/gtest.h>

#include <vector>

#include "rt/executive.hpp"

namespace {
using hsim::rt::OverrunPolicy;
using hsim::rt::TaskSpec;

struct Trace {
  std::vector<std::pair<int, std::uint64_t>> events;  // (task id, tick)
};

class Recorder final : public hsim::rt::Task {
 public:
  Recorder(int id, Trace& t) : id_(id), trace_(t) {}
  void step(const hsim::rt::TickContext& ctx) noexcept override { trace_.events.emplace_back(id_, ctx.tick); }

 private:
  int id_;
  Trace& trace_;
};

constexpr TaskSpec kTable[] = {
    {"autopilot", 8, 0, 100, OverrunPolicy::kSkipToLatest},
    {"dynamics", 1, 0, 100, OverrunPolicy::kRunLate},
    {"visual", 6, 0, 100, OverrunPolicy::kSkipToLatest},
    {"sas", 2, 1, 100, OverrunPolicy::kSkipToLatest},
};

Trace run_once(std::uint64_t ticks) {
  Trace trace;
  trace.events.reserve(1000);
  Recorder a(0, trace), d(1, trace), v(2, trace), s(3, trace);
  const hsim::rt::ScheduledTask table[] = {{kTable[0], &a}, {kTable[1], &d}, {kTable[2], &v}, {kTable[3], &s}};
  hsim::rt::ExecutiveOptions o;
  o.clock = hsim::rt::ClockKind::kVirtual;
  hsim::rt::Executive ex(table, o);
  EXPECT_TRUE(ex.run(ticks)) << ex.error();
  EXPECT_EQ(ex.stats(1).releases.load(), ticks);
  EXPECT_EQ(ex.stats(0).releases.load(), (ticks + 7) / 8);
  EXPECT_EQ(ex.stats(3).releases.load(), ticks / 2);
  EXPECT_EQ(ex.ticks_done(), ticks);
  return trace;
}
}  // namespace

TEST(VirtualClock, PriorityOrderWithinATickAndDivisors) {
  const Trace t = run_once(48);
  // Tick 0: dynamics (prio 80), visual (divisor 6), autopilot (divisor 8); sas has offset 1.
  ASSERT_GE(t.events.size(), 3u);
  EXPECT_EQ(t.events[0], std::make_pair(1, std::uint64_t{0}));
  EXPECT_EQ(t.events[1], std::make_pair(2, std::uint64_t{0}));
  EXPECT_EQ(t.events[2], std::make_pair(0, std::uint64_t{0}));
  EXPECT_EQ(t.events[3], std::make_pair(1, std::uint64_t{1}));
  EXPECT_EQ(t.events[4], std::make_pair(3, std::uint64_t{1}));
  for (auto [id, tick] : t.events) {
    if (id == 0) {
      EXPECT_EQ(tick % 8, 0u);
    }
    if (id == 2) {
      EXPECT_EQ(tick % 6, 0u);
    }
    if (id == 3) {
      EXPECT_EQ(tick % 2, 1u);
    }
  }
}

TEST(VirtualClock, Deterministic) { EXPECT_EQ(run_once(200).events, run_once(200).events); }

TEST(VirtualClock, UnschedulableTableIsRefusedWithNumbers) {
  constexpr TaskSpec heavy[] = {
      {"dynamics", 1, 0, 2000, OverrunPolicy::kRunLate},
      {"visual", 2, 0, 2000, OverrunPolicy::kSkipToLatest},
  };
  Trace trace;
  Recorder a(0, trace), b(1, trace);
  const hsim::rt::ScheduledTask table[] = {{heavy[0], &a}, {heavy[1], &b}};
  hsim::rt::ExecutiveOptions o;
  o.clock = hsim::rt::ClockKind::kVirtual;
  o.tick_ns = 2'600'000;
  hsim::rt::Executive ex(table, o);
  EXPECT_FALSE(ex.run(10));
  EXPECT_NE(ex.error().find("visual"), std::string::npos) << ex.error();
  EXPECT_NE(ex.error().find("MISSES"), std::string::npos) << ex.error();
  EXPECT_TRUE(trace.events.empty());
}
