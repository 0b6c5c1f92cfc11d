#pragma once
// Per-task statistics in preallocated storage (RTEMS rate-monotonic style
// plus wake-up and response-time histograms). Written only by the task's own
// thread; the counters a live status line needs are relaxed atomics so that
// another thread may read them while the task runs. Histograms are read after
// the run has stopped.
#include <array>
#include <atomic>
#include <cstdint>
#include <limits>

#include "rt/histogram.hpp"
#include "rt/time.hpp"

namespace hsim::rt {

// 10 ms of 1 us bins: more than three periods of the 2.6 ms base tick.
inline constexpr std::size_t kHistogramBins = 10'000;

struct MinMaxSum {
  Nanos min = std::numeric_limits<Nanos>::max();
  Nanos max = 0;
  std::int64_t sum = 0;
  std::uint64_t n = 0;
  void add(Nanos v) noexcept {
    if (v < min) min = v;
    if (v > max) max = v;
    sum += v;
    ++n;
  }
  double mean() const noexcept { return n ? static_cast<double>(sum) / static_cast<double>(n) : 0.0; }
  Nanos min_or_zero() const noexcept { return n ? min : 0; }
};

enum class MissCause : std::uint8_t {
  kLateWakeup,  // the release itself woke up late (scheduler/kernel latency)
  kLongStep,    // the job used more CPU than its deadline allows
  kPreempted,   // wall time far above CPU time: another thread or the host ran
  kBacklog,     // started late because this task's previous job was still running into its release
  kCount
};

// One deadline miss, as the job that missed saw it: which release, and the
// three parts of its response time.
struct MissRecord {
  std::uint64_t tick = 0;    // base tick of the release
  Nanos wakeup_late_ns = 0;  // release to wake-up
  Nanos cpu_ns = 0;          // the job's own time
  Nanos preempted_ns = 0;    // the rest of the response time
  MissCause cause = MissCause::kCount;
};
inline constexpr std::size_t kMissLogSize = 64;  // the first misses of a run, kept in full

class TaskStats {
 public:
  // Live counters (relaxed atomics, single writer).
  std::atomic<std::uint64_t> releases{0};
  std::atomic<std::uint64_t> deadline_misses{0};
  std::atomic<std::uint64_t> skipped_releases{0};
  std::atomic<std::uint64_t> late_releases{0};
  std::atomic<std::uint64_t> budget_overruns{0};
  std::atomic<Nanos> wakeup_max_ns{0};
  std::atomic<Nanos> response_max_ns{0};
  std::atomic<std::uint64_t> miss_causes[static_cast<int>(MissCause::kCount)]{};
  // The first kMissLogSize misses (preallocated; the count is published
  // after the record is written).
  std::array<MissRecord, kMissLogSize> miss_log{};
  std::atomic<std::uint32_t> miss_log_count{0};
  void log_miss(const MissRecord& r) noexcept {
    const std::uint32_t n = miss_log_count.load(std::memory_order_relaxed);
    if (n >= kMissLogSize) return;
    miss_log[n] = r;
    miss_log_count.store(n + 1, std::memory_order_release);
  }

  // Read after the run.
  MinMaxSum cpu;
  MinMaxSum response;
  MinMaxSum wakeup;
  Histogram<kHistogramBins> wakeup_hist;
  Histogram<kHistogramBins> response_hist;
  Histogram<kHistogramBins> cpu_hist;

  void bump(std::atomic<std::uint64_t>& c) noexcept {
    c.store(c.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
  }
  void raise_max(std::atomic<Nanos>& m, Nanos v) noexcept {
    if (v > m.load(std::memory_order_relaxed)) m.store(v, std::memory_order_relaxed);
  }
  std::uint64_t misses_by(MissCause c) const noexcept {
    return miss_causes[static_cast<int>(c)].load(std::memory_order_relaxed);
  }

  void reset() noexcept;
};

}  // namespace hsim::rt
