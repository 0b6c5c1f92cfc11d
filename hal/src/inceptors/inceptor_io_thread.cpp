#include "hal/inceptors/inceptor_io_thread.hpp"

#include <errno.h>
#include <pthread.h>
#include <sched.h>
#include <sys/epoll.h>
#include <sys/eventfd.h>
#include <sys/timerfd.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include <fmt/format.h>

namespace hsim::hal {

namespace {
constexpr std::uint64_t kTimerKey = ~std::uint64_t{0};
constexpr std::uint64_t kStopKey = ~std::uint64_t{0} - 1;
}  // namespace

InceptorIoThread::InceptorIoThread(const RigSpec& rig, std::vector<std::unique_ptr<InceptorSource>> sources,
                                   IoThreadOptions opt)
    : hub_(rig),
      sources_(std::move(sources)),
      watched_fd_(sources_.size(), -1),
      opt_(opt),
      rescan_ns_(static_cast<rt::Nanos>(std::llround(std::max(10.0, rig.rescan_ms) * 1e6))) {
  if (sources_.size() != rig.devices.size()) throw std::invalid_argument("one source per rig device");
  const rt::Nanos now = rt::monotonic_now();
  for (std::size_t i = 0; i < sources_.size(); ++i) hub_.set_connected(i, sources_[i]->connected(), now);
  counters_copy_.n_devices = sources_.size();
}

InceptorIoThread::~InceptorIoThread() {
  stop();
  for (int fd : {epoll_, timer_, stop_}) {
    if (fd >= 0) ::close(fd);
  }
}

std::string InceptorIoThread::start() {
  epoll_ = ::epoll_create1(EPOLL_CLOEXEC);
  timer_ = ::timerfd_create(CLOCK_MONOTONIC, TFD_NONBLOCK | TFD_CLOEXEC);
  stop_ = ::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
  if (epoll_ < 0 || timer_ < 0 || stop_ < 0) return fmt::format("epoll/timerfd/eventfd: {}", std::strerror(errno));
  epoll_event ev{};
  ev.events = EPOLLIN;
  ev.data.u64 = kTimerKey;
  ::epoll_ctl(epoll_, EPOLL_CTL_ADD, timer_, &ev);
  ev.data.u64 = kStopKey;
  ::epoll_ctl(epoll_, EPOLL_CTL_ADD, stop_, &ev);
  for (std::size_t i = 0; i < sources_.size(); ++i) watch(i);
  running_.store(true, std::memory_order_release);
  thread_ = std::thread([this] { run(); });
  if (opt_.priority > 0) {
    sched_param sp{};
    sp.sched_priority = opt_.priority;
    const int rc = pthread_setschedparam(thread_.native_handle(), SCHED_FIFO, &sp);
    if (rc != 0)
      sched_problem_ = fmt::format("inceptor I/O thread SCHED_FIFO {}: {}", opt_.priority, std::strerror(rc));
  }
  if (opt_.cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(static_cast<unsigned>(opt_.cpu), &set);
    pthread_setaffinity_np(thread_.native_handle(), sizeof set, &set);
  }
  pthread_setname_np(thread_.native_handle(), "hsim-inceptors");
  return {};
}

void InceptorIoThread::stop() noexcept {
  if (!thread_.joinable()) return;
  const std::uint64_t one = 1;
  [[maybe_unused]] const ssize_t w = ::write(stop_, &one, sizeof one);
  thread_.join();
  running_.store(false, std::memory_order_release);
}

void InceptorIoThread::watch(std::size_t i) noexcept {
  const int fd = sources_[i]->fd();
  if (fd == watched_fd_[i]) return;
  if (watched_fd_[i] >= 0) ::epoll_ctl(epoll_, EPOLL_CTL_DEL, watched_fd_[i], nullptr);
  watched_fd_[i] = -1;
  if (fd >= 0 && epoll_ >= 0) {
    epoll_event ev{};
    ev.events = EPOLLIN;
    ev.data.u64 = i;
    if (::epoll_ctl(epoll_, EPOLL_CTL_ADD, fd, &ev) == 0) watched_fd_[i] = fd;
  }
}

void InceptorIoThread::poll_source(std::size_t i, rt::Nanos now) noexcept {
  SourceOutput out;
  const PollStatus st = sources_[i]->poll(out, now);
  hub_.merge(i, out, now);
  if (st == PollStatus::kDisconnected) {
    hub_.set_connected(i, false, now);
    if (watched_fd_[i] >= 0) {
      ::epoll_ctl(epoll_, EPOLL_CTL_DEL, watched_fd_[i], nullptr);
      watched_fd_[i] = -1;
    }
  }
}

void InceptorIoThread::rescan(rt::Nanos now) {
  for (std::size_t i = 0; i < sources_.size(); ++i) {
    if (sources_[i]->connected()) continue;
    bool ok = false;
    try {
      ok = sources_[i]->reopen();
    } catch (...) {
      ok = false;
    }
    if (ok) {
      hub_.set_connected(i, true, now);
      watch(i);
      poll_source(i, now);
    }
  }
}

void InceptorIoThread::publish(rt::Nanos now) noexcept {
  std::uint64_t rejected = 0;
  for (std::size_t i = 0; i < sources_.size(); ++i) {
    counters_copy_.devices[i] = sources_[i]->counters();
    counters_copy_.connected[i] = sources_[i]->connected();
    rejected += sources_[i]->counters().rejected();
  }
  hub_.set_rejected_total(rejected);
  InceptorSample& s = hub_.mutable_sample();
  s.seq = ++seq_;
  s.t_publish_ns = now;
  latest_.publish(s);
  s.status &= ~(kStatusResynced | kStatusRejecting);  // one-shot flags go out once
  counters_copy_.hub = hub_.counters();
  counters_copy_.publications = seq_;
  counters_.publish(counters_copy_);
}

void InceptorIoThread::arm_timer(rt::Nanos now) noexcept {
  rt::Nanos next = hub_.next_deadline_ns();
  for (const auto& s : sources_) {
    const rt::Nanos t = s->next_event_ns();
    if (t >= 0) next = std::min(next, t);
  }
  for (std::size_t i = 0; i < sources_.size(); ++i) {
    if (!sources_[i]->connected()) next = std::min(next, next_rescan_ns_);
  }
  next = std::max(next, now + 100'000);  // at most 10 kHz of timer wake-ups
  itimerspec its{};
  if (next < INT64_MAX / 2) its.it_value = rt::to_timespec(next);
  ::timerfd_settime(timer_, TFD_TIMER_ABSTIME, &its, nullptr);
}

void InceptorIoThread::step_virtual(rt::Nanos now) noexcept {
  for (std::size_t i = 0; i < sources_.size(); ++i) {
    if (sources_[i]->connected() || sources_[i]->fd() >= 0) poll_source(i, now);
  }
  hub_.update(now);
  publish(now);
}

void InceptorIoThread::run() noexcept {
  constexpr int kMaxEvents = 32;
  epoll_event evs[kMaxEvents];
  rt::Nanos now = rt::monotonic_now();
  next_rescan_ns_ = now + rescan_ns_;
  for (std::size_t i = 0; i < sources_.size(); ++i) {
    if (sources_[i]->connected()) poll_source(i, now);
  }
  hub_.update(now);
  publish(now);
  for (;;) {
    arm_timer(now);
    const int n = ::epoll_wait(epoll_, evs, kMaxEvents, -1);
    now = rt::monotonic_now();
    ++counters_copy_.wakeups;
    if (n < 0 && errno != EINTR) break;
    bool stop = false;
    for (int k = 0; k < n; ++k) {
      const std::uint64_t key = evs[k].data.u64;
      if (key == kStopKey) {
        stop = true;
      } else if (key == kTimerKey) {
        std::uint64_t expirations = 0;
        [[maybe_unused]] const ssize_t r = ::read(timer_, &expirations, sizeof expirations);
      } else if (key < sources_.size()) {
        poll_source(key, now);
        if ((evs[k].events & (EPOLLHUP | EPOLLERR)) != 0 && sources_[key]->connected()) {
          // The descriptor says the device is gone even if read() has not yet.
          SourceOutput out;
          if (sources_[key]->poll(out, now) == PollStatus::kDisconnected || (evs[k].events & EPOLLHUP) != 0) {
            hub_.set_connected(key, sources_[key]->connected(), now);
          }
        }
      }
    }
    if (stop) break;
    // Time-driven sources (scripted, replay, external) whose instant has come.
    for (std::size_t i = 0; i < sources_.size(); ++i) {
      if (sources_[i]->fd() < 0 && sources_[i]->connected()) {
        const rt::Nanos t = sources_[i]->next_event_ns();
        if (t >= 0 && t <= now) poll_source(i, now);
      }
    }
    if (now >= next_rescan_ns_) {
      rescan(now);
      next_rescan_ns_ = now + rescan_ns_;
    }
    hub_.update(now);
    publish(now);
  }
  running_.store(false, std::memory_order_release);
}

}  // namespace hsim::hal
