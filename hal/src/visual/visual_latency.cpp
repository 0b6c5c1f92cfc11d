#include "hal/visual/visual_latency.hpp"

namespace hsim::hal {

const char* to_string(LatencyCause c) noexcept {
  switch (c) {
    case LatencyCause::kLateRelease: return "late release";
    case LatencyCause::kLongStep: return "long step";
    case LatencyCause::kPreemption: return "preemption";
    case LatencyCause::kSlowSend: return "slow send";
    case LatencyCause::kCount: break;
  }
  return "?";
}

LatencyFrame LatencyMonitor::add(const VisualFrame& f, rt::Nanos send_end_ns) noexcept {
  ++frames_;
  LatencyFrame r;
  const VisualTimestamps& t = f.t;
  const bool present = t.dynamics_read_ns > 0 && t.dynamics_end_ns > 0 && t.visual_start_ns > 0 && send_end_ns > 0;
  const bool ordered = present && t.dynamics_read_ns <= t.dynamics_end_ns && t.dynamics_end_ns <= t.visual_start_ns &&
                       t.visual_start_ns <= send_end_ns && t.dynamics_cpu_ns >= 0;
  if (!ordered) {
    ++unmeasured_;
    return r;
  }
  r.measured = true;
  r.latency_ns = send_end_ns - t.dynamics_read_ns;
  const rt::Nanos step_wall = t.dynamics_end_ns - t.dynamics_read_ns;
  r.step_cpu_ns = t.dynamics_cpu_ns > 0 && t.dynamics_cpu_ns <= step_wall ? t.dynamics_cpu_ns : step_wall;
  r.step_preempted_ns = step_wall - r.step_cpu_ns;
  r.release_wait_ns = t.visual_start_ns - t.dynamics_end_ns;
  r.send_ns = send_end_ns - t.visual_start_ns;
  latency_.add(r.latency_ns);
  parts_[static_cast<std::size_t>(LatencyCause::kLongStep)].add(r.step_cpu_ns);
  parts_[static_cast<std::size_t>(LatencyCause::kPreemption)].add(r.step_preempted_ns);
  parts_[static_cast<std::size_t>(LatencyCause::kLateRelease)].add(r.release_wait_ns);
  parts_[static_cast<std::size_t>(LatencyCause::kSlowSend)].add(r.send_ns);
  if (t.inceptor_rx_ns > 0 && t.inceptor_rx_ns <= t.dynamics_read_ns) {
    r.input_age_ns = t.dynamics_read_ns - t.inceptor_rx_ns;
    input_age_.add(r.input_age_ns);
  }
  r.phase_ticks = f.tick >= f.inceptor_first_tick ? f.tick - f.inceptor_first_tick : 0;
  ++phase_[r.phase_ticks < kPhaseBins ? r.phase_ticks : kPhaseBins - 1];

  if (r.latency_ns > budget_ns_) {
    r.violation = true;
    r.cause = LatencyCause::kLongStep;
    rt::Nanos largest = r.step_cpu_ns;
    if (r.step_preempted_ns > largest) {
      largest = r.step_preempted_ns;
      r.cause = LatencyCause::kPreemption;
    }
    if (r.release_wait_ns > largest) {
      largest = r.release_wait_ns;
      r.cause = LatencyCause::kLateRelease;
    }
    if (r.send_ns > largest) {
      r.cause = LatencyCause::kSlowSend;
    }
    ++violations_;
    ++by_cause_[static_cast<std::size_t>(r.cause)];
  }
  return r;
}

void LatencyMonitor::reset() noexcept {
  frames_ = unmeasured_ = violations_ = 0;
  by_cause_.fill(0);
  parts_.fill(LatencyPart{});
  latency_.reset();
  input_age_.reset();
  phase_.fill(0);
}

}  // namespace hsim::hal
