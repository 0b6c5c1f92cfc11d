// Stick-to-display bookkeeping against hand-built timestamp chains: the
// figures are exact differences of the given instants (no tolerance needed),
// each violation cause is produced by making its interval the largest.
#include <gtest/gtest.h>

#include "hal/visual/visual_latency.hpp"
#include "rt/alloc_counter.hpp"

namespace {

using namespace hsim::hal;
constexpr std::int64_t kDt = 2'598'720;  // rotor tick, ns (config/executive.toml defaults)

// A chain starting at t0: read, step (cpu of it), end, visual start, send end.
struct Chain {
  std::int64_t rx = 0, read = 0, cpu = 0, end = 0, start = 0, send_end = 0;
  std::uint64_t tick = 600, first_tick = 600;
};
VisualFrame frame(const Chain& c) {
  VisualFrame f;
  f.tick = c.tick;
  f.inceptor_first_tick = c.first_tick;
  f.t.inceptor_rx_ns = c.rx;
  f.t.dynamics_read_ns = c.read;
  f.t.dynamics_cpu_ns = c.cpu;
  f.t.dynamics_end_ns = c.end;
  f.t.visual_start_ns = c.start;
  return f;
}
constexpr std::int64_t T0 = 5'000'000'000;

TEST(VisualLatency, WithinBudget) {
  LatencyMonitor m(kDt);
  Chain c{T0 - 300'000, T0, 350'000, T0 + 400'000, T0 + 420'000, T0 + 480'000};
  const LatencyFrame r = m.add(frame(c), c.send_end);
  ASSERT_TRUE(r.measured);
  EXPECT_FALSE(r.violation);
  EXPECT_EQ(r.latency_ns, 480'000);
  EXPECT_EQ(r.input_age_ns, 300'000);
  EXPECT_EQ(r.step_cpu_ns, 350'000);
  EXPECT_EQ(r.step_preempted_ns, 50'000);
  EXPECT_EQ(r.release_wait_ns, 20'000);
  EXPECT_EQ(r.send_ns, 60'000);
  EXPECT_EQ(m.violations(), 0u);
  EXPECT_EQ(m.latency().count(), 1u);
  EXPECT_EQ(m.latency().bin(480), 1u);
  EXPECT_EQ(m.input_age().bin(300), 1u);
  EXPECT_EQ(m.phase_count(0), 1u);
}

TEST(VisualLatency, EachCauseIsTheLargestInterval) {
  LatencyMonitor m(kDt);
  // Long step: 2.7 ms of CPU after the read.
  Chain ls{T0 - 1000, T0, 2'700'000, T0 + 2'700'000, T0 + 2'710'000, T0 + 2'760'000};
  EXPECT_EQ(m.add(frame(ls), ls.send_end).cause, LatencyCause::kLongStep);
  // Preemption: the step took 2.8 ms of wall time but 0.3 ms of CPU.
  Chain pr{T0 - 1000, T0, 300'000, T0 + 2'800'000, T0 + 2'810'000, T0 + 2'860'000};
  EXPECT_EQ(m.add(frame(pr), pr.send_end).cause, LatencyCause::kPreemption);
  // Late release: the visual job started 2.5 ms after the step ended.
  Chain lr{T0 - 1000, T0, 300'000, T0 + 300'000, T0 + 2'800'000, T0 + 2'850'000};
  EXPECT_EQ(m.add(frame(lr), lr.send_end).cause, LatencyCause::kLateRelease);
  // Slow send: encoding and send() took 2.5 ms.
  Chain ss{T0 - 1000, T0, 300'000, T0 + 300'000, T0 + 310'000, T0 + 2'810'000};
  EXPECT_EQ(m.add(frame(ss), ss.send_end).cause, LatencyCause::kSlowSend);
  EXPECT_EQ(m.violations(), 4u);
  for (auto c :
       {LatencyCause::kLongStep, LatencyCause::kPreemption, LatencyCause::kLateRelease, LatencyCause::kSlowSend})
    EXPECT_EQ(m.violations_by(c), 1u) << to_string(c);
  EXPECT_EQ(m.worst_latency_ns(), 2'860'000);
  // Parts over the four frames: step CPU 2.7 + 0.3 + 0.3 + 0.3 ms, mean 0.9 ms; max 2.7 ms.
  EXPECT_DOUBLE_EQ(m.part_mean_ns(LatencyCause::kLongStep), 900'000.0);
  EXPECT_EQ(m.part(LatencyCause::kLongStep).max_ns, 2'700'000);
  EXPECT_EQ(m.part(LatencyCause::kPreemption).max_ns, 2'500'000);
  EXPECT_EQ(m.part(LatencyCause::kLateRelease).max_ns, 2'500'000);
  EXPECT_EQ(m.part(LatencyCause::kSlowSend).max_ns, 2'500'000);
}

TEST(VisualLatency, BudgetIsInclusive) {
  LatencyMonitor m(kDt);
  Chain c{0, T0, 1'000'000, T0 + 1'000'000, T0 + 1'000'000, T0 + kDt};
  EXPECT_FALSE(m.add(frame(c), c.send_end).violation);  // exactly one dt is within the budget
  c.send_end += 1;
  EXPECT_TRUE(m.add(frame(c), c.send_end).violation);
}

TEST(VisualLatency, UnknownCpuTimeCountsTheStepAsCpu) {
  LatencyMonitor m(kDt);
  Chain c{0, T0, 0, T0 + 2'700'000, T0 + 2'710'000, T0 + 2'760'000};
  const LatencyFrame r = m.add(frame(c), c.send_end);
  EXPECT_EQ(r.step_cpu_ns, 2'700'000);
  EXPECT_EQ(r.step_preempted_ns, 0);
  EXPECT_EQ(r.cause, LatencyCause::kLongStep);
  EXPECT_EQ(m.input_age().count(), 0u);  // no kernel receive time: no input age
}

TEST(VisualLatency, MissingOrDisorderedTimestampsAreUnmeasured) {
  LatencyMonitor m(kDt);
  EXPECT_FALSE(m.add(VisualFrame{}, 0).measured);
  Chain back{0, T0, 0, T0 - 1, T0, T0 + 10};  // step ends before it read
  EXPECT_FALSE(m.add(frame(back), back.send_end).measured);
  EXPECT_EQ(m.unmeasured(), 2u);
  EXPECT_EQ(m.frames(), 2u);
  EXPECT_EQ(m.latency().count(), 0u);
}

TEST(VisualLatency, DecimationPhaseIsReportedSeparately) {
  // Visual every 6 ticks; a sample first read 0..5 ticks before the visual tick.
  LatencyMonitor m(kDt);
  for (std::uint64_t k = 0; k < 6; ++k) {
    Chain c{T0 - 100'000 - static_cast<std::int64_t>(k) * kDt,
            T0,
            300'000,
            T0 + 300'000,
            T0 + 310'000,
            T0 + 400'000,
            600,
            600 - k};
    const LatencyFrame r = m.add(frame(c), c.send_end);
    EXPECT_EQ(r.phase_ticks, k);
    EXPECT_EQ(r.latency_ns, 400'000);  // the decimation wait is not stick-to-display latency...
    EXPECT_EQ(r.input_age_ns, 100'000 + static_cast<std::int64_t>(k) * kDt);  // ...it is input age
  }
  for (std::size_t k = 0; k < 6; ++k) EXPECT_EQ(m.phase_count(k), 1u);
  EXPECT_EQ(m.violations(), 0u);
}

TEST(VisualLatency, AddAllocatesNothing) {
  LatencyMonitor m(kDt);
  std::uint64_t allocs = 0;
  {
    hsim::rt::alloc_counter::Scope scope;
    for (std::int64_t i = 0; i < 10'000; ++i) {
      Chain c{T0 - 1000, T0 + i, 300'000, T0 + i + 300'000, T0 + i + 310'000, T0 + i + 400'000 + i};
      m.add(frame(c), c.send_end);
    }
    allocs = scope.allocations();
  }
  EXPECT_EQ(allocs, 0u);
  EXPECT_EQ(m.latency().count(), 10'000u);
}

}  // namespace
