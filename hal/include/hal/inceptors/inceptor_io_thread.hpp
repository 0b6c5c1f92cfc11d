#pragma once
// The inceptor I/O thread: one epoll loop over every device's descriptor,
// woken by input (never polling), by a timerfd at the next staleness
// deadline, scripted/replay instant or rescan for unplugged devices, and by
// an eventfd to stop. After each wake-up it merges what was read into the
// hub and publishes the sample through rt::Latest<InceptorSample>, which
// the dynamics task reads once per step.
#include <atomic>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "hal/inceptors/inceptor_hub.hpp"
#include "hal/inceptors/inceptor_source.hpp"
#include "rt/latest.hpp"

namespace hsim::hal {

struct IoThreadOptions {
  int priority = 0;  // SCHED_FIFO priority of the I/O thread; 0 = SCHED_OTHER
  int cpu = -1;      // CPU affinity; -1 = any
};

// A copy of every counter, published by the I/O thread for reports.
struct InceptorCounters {
  static constexpr std::size_t kMax = InceptorHub::kMaxDevices;
  std::array<SourceCounters, kMax> devices{};
  std::array<bool, kMax> connected{};
  std::size_t n_devices = 0;
  HubCounters hub{};
  std::uint64_t wakeups = 0;
  std::uint64_t publications = 0;
};

// Builds the sources of a rig (inceptor_factory.cpp). Throws std::runtime_error
// for a source that cannot be created at all (bad file, bad address); a
// device that is merely absent is created closed and looked for again.
std::unique_ptr<InceptorSource> make_source(const DeviceSpec& spec);

class InceptorIoThread {
 public:
  // `sources[i]` belongs to rig.devices[i].
  InceptorIoThread(const RigSpec& rig, std::vector<std::unique_ptr<InceptorSource>> sources, IoThreadOptions opt = {});
  ~InceptorIoThread();
  InceptorIoThread(const InceptorIoThread&) = delete;
  InceptorIoThread& operator=(const InceptorIoThread&) = delete;

  // Starts the thread; returns an empty string, or why it could not start.
  std::string start();
  void stop() noexcept;
  bool running() const noexcept { return running_.load(std::memory_order_acquire); }

  const rt::Latest<InceptorSample>& latest() const noexcept { return latest_; }
  const rt::Latest<InceptorCounters>& counters() const noexcept { return counters_; }
  // Events for the non-RT logger (single consumer).
  bool pop_event(InceptorEvent& e) noexcept { return hub_.events().pop(e); }
  const RigSpec& rig() const noexcept { return hub_.rig(); }
  InceptorSource& source(std::size_t i) noexcept { return *sources_[i]; }
  const std::string& sched_problem() const noexcept { return sched_problem_; }

  // Same work as one wake-up of the thread, for a caller that drives the hub
  // itself on virtual time (replays, tests): polls every source, judges
  // staleness at `now`, publishes. Never call while the thread runs.
  void step_virtual(rt::Nanos now) noexcept;

 private:
  void run() noexcept;
  void poll_source(std::size_t i, rt::Nanos now) noexcept;
  void publish(rt::Nanos now) noexcept;
  void arm_timer(rt::Nanos now) noexcept;
  void rescan(rt::Nanos now);
  void watch(std::size_t i) noexcept;

  InceptorHub hub_;
  std::vector<std::unique_ptr<InceptorSource>> sources_;
  std::vector<int> watched_fd_;
  IoThreadOptions opt_;
  rt::Latest<InceptorSample> latest_;
  rt::Latest<InceptorCounters> counters_;
  InceptorCounters counters_copy_{};
  std::uint64_t seq_ = 0;
  int epoll_ = -1;
  int timer_ = -1;
  int stop_ = -1;
  rt::Nanos next_rescan_ns_ = 0;
  rt::Nanos rescan_ns_;
  std::thread thread_;
  std::atomic<bool> running_{false};
  std::string sched_problem_;
};

}  // namespace hsim::hal
