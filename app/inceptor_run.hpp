#pragma once
// The inceptors of a real-time `hsim run`: the rig's sources on their I/O
// thread (hal::InceptorIoThread), the staleness/failure events collected off
// the periodic path, and the "inceptors" section of summary.json (input age
// at the dynamics task per source, events with their sim times, counters).
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "hal/inceptors/inceptor_hub.hpp"
#include "hal/inceptors/inceptor_io_thread.hpp"
#include "tasks/simulation.hpp"

namespace hsim::app {

class InceptorRun {
 public:
  // Builds every source of `rig` and starts the I/O thread (SCHED_FIFO
  // `priority` when > 0, on `cpu` when >= 0). Throws std::runtime_error.
  InceptorRun(const hal::RigSpec& rig, int priority, int cpu);
  ~InceptorRun();
  InceptorRun(const InceptorRun&) = delete;
  InceptorRun& operator=(const InceptorRun&) = delete;

  const rt::Latest<hal::InceptorSample>& latest() const noexcept { return io_->latest(); }
  std::size_t sources() const noexcept { return io_->rig().devices.size(); }
  const std::string& sched_problem() const noexcept { return io_->sched_problem(); }
  // Moves the hub's events into the log (call from one non-RT thread, often
  // enough that the 256-event ring does not fill: the run's event log, every
  // 10 ms); returns how many arrived. events() holds them all, in order.
  std::size_t drain();
  const std::vector<hal::InceptorEvent>& events() const noexcept { return events_; }
  // One event as summary.json and events.jsonl give it (sim time, kind,
  // consequence, device, channel, text).
  nlohmann::json event_json(const hal::InceptorEvent& e, const tasks::Simulation& sim) const;
  void stop();
  // summary.json "inceptors": per source the input age at the dynamics task
  // (p50/p99/max/mean, us), the events (caution at stale, fail-safe at
  // failed) with their sim times, and the hub/source counters.
  nlohmann::json report(const tasks::Simulation& sim);

 private:
  std::unique_ptr<hal::InceptorIoThread> io_;
  std::vector<hal::InceptorEvent> events_;
};

}  // namespace hsim::app
