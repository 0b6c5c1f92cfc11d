#pragma once
// Stick-to-display bookkeeping, per visual frame, from the timestamps the
// frame carries (docs/visual.md, "Latency"). Pure: no clock, no I/O; fixed
// storage (1 us histograms), no allocation per frame.
//
//   stick-to-display L = send_end - dynamics_read
//     (the dynamics step whose state the frame shows read the inceptor sample
//     -> the first datagram of the frame has left the socket); checked
//     against the budget (one dt) on every frame.
//   input age A = dynamics_read - inceptor_rx (kernel receive -> that read);
//     it includes the decimation wait when the sample was first read on an
//     earlier tick.
//   decimation phase P = tick - inceptor_first_tick, in ticks: how many
//     dynamics steps ago the sample was first read (0 .. divisor - 1 for an
//     inceptor faster than the visual rate). First-read-to-display is
//     P * dt + L; end to end, kernel receive to socket, is A + L.
//
// L splits into three consecutive intervals plus the step's own preemption:
//   step CPU      dynamics_cpu                      (CPU time of the step after the read)
//   step preempted (dynamics_end - dynamics_read) - dynamics_cpu
//   release wait  visual_start - dynamics_end       (the visual job started late after the step)
//   send          send_end - visual_start           (encoding and the send() calls)
// A violation (L > budget) is attributed to the largest of them:
//   long step <- step CPU, preemption <- step preempted, late release <-
//   release wait, slow send <- send. Without a CPU time (dynamics_cpu = 0) the
//   whole step counts as CPU (long step).
#include <array>
#include <cstdint>

#include "hal/visual/visual_frame.hpp"
#include "rt/histogram.hpp"
#include "rt/time.hpp"

namespace hsim::hal {

enum class LatencyCause : std::uint8_t { kLateRelease, kLongStep, kPreemption, kSlowSend, kCount };
const char* to_string(LatencyCause c) noexcept;

// Where L goes, over all measured frames: the four parts above (indexed by
// the cause each one stands for).
struct LatencyPart {
  std::int64_t sum_ns = 0;
  rt::Nanos max_ns = 0;
  void add(rt::Nanos v) noexcept {
    sum_ns += v;
    if (v > max_ns) max_ns = v;
  }
};

struct LatencyFrame {
  bool measured = false;  // all needed timestamps present and ordered
  bool violation = false;
  LatencyCause cause = LatencyCause::kLongStep;  // meaningful if violation
  rt::Nanos latency_ns = 0;
  rt::Nanos input_age_ns = 0;
  std::uint64_t phase_ticks = 0;
  rt::Nanos step_cpu_ns = 0;
  rt::Nanos step_preempted_ns = 0;
  rt::Nanos release_wait_ns = 0;
  rt::Nanos send_ns = 0;
};

// About 320 KB (two 20,000-bin histograms): create it once, off the periodic
// path (e.g. std::make_unique at start), then add() every frame. Single
// writer; read the results after the run or from the same thread.
class LatencyMonitor {
 public:
  static constexpr std::size_t kBins = 20'000;   // 20 ms in 1 us bins, then overflow
  static constexpr std::size_t kPhaseBins = 64;  // phase in ticks; the last bin holds >= 63

  explicit LatencyMonitor(rt::Nanos budget_ns) noexcept : budget_ns_(budget_ns) {}

  // send_end_ns: VisualSendResult::first_send_end_ns of the frame.
  LatencyFrame add(const VisualFrame& frame, rt::Nanos send_end_ns) noexcept;

  rt::Nanos budget_ns() const noexcept { return budget_ns_; }
  std::uint64_t frames() const noexcept { return frames_; }
  std::uint64_t unmeasured() const noexcept { return unmeasured_; }
  std::uint64_t violations() const noexcept { return violations_; }
  std::uint64_t violations_by(LatencyCause c) const noexcept { return by_cause_[static_cast<std::size_t>(c)]; }
  const rt::Histogram<kBins>& latency() const noexcept { return latency_; }
  const rt::Histogram<kBins>& input_age() const noexcept { return input_age_; }
  std::uint64_t phase_count(std::size_t ticks) const noexcept {
    return phase_[ticks < kPhaseBins ? ticks : kPhaseBins - 1];
  }
  rt::Nanos worst_latency_ns() const noexcept { return latency_.max_ns(); }
  // Mean and maximum of each part of L: step CPU (kLongStep), step preempted
  // (kPreemption), release wait (kLateRelease), send (kSlowSend).
  const LatencyPart& part(LatencyCause c) const noexcept { return parts_[static_cast<std::size_t>(c)]; }
  double part_mean_ns(LatencyCause c) const noexcept {
    const std::uint64_t n = frames_ - unmeasured_;
    return n ? static_cast<double>(part(c).sum_ns) / static_cast<double>(n) : 0.0;
  }
  void reset() noexcept;

 private:
  rt::Nanos budget_ns_;
  std::uint64_t frames_ = 0;
  std::uint64_t unmeasured_ = 0;
  std::uint64_t violations_ = 0;
  std::array<std::uint64_t, static_cast<std::size_t>(LatencyCause::kCount)> by_cause_{};
  std::array<LatencyPart, static_cast<std::size_t>(LatencyCause::kCount)> parts_{};
  rt::Histogram<kBins> latency_;
  rt::Histogram<kBins> input_age_;
  std::array<std::uint64_t, kPhaseBins> phase_{};
};

}  // namespace hsim::hal
