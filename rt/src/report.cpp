#include "rt/report.hpp"

#include <fmt/format.h>

namespace hsim::rt {

const char* cause_name(MissCause c) noexcept {
  switch (c) {
    case MissCause::kLateWakeup: return "late_wakeup";
    case MissCause::kLongStep: return "long_step";
    case MissCause::kPreempted: return "preempted";
    case MissCause::kBacklog: return "backlog";
    case MissCause::kCount: break;
  }
  return "unknown";
}

namespace {
double us(Nanos ns) { return static_cast<double>(ns) / 1e3; }
double us(double ns) { return ns / 1e3; }

// Every logged miss: when (tick and simulated time), why, and its parts.
nlohmann::json miss_list(const TaskStats& s, Nanos tick_ns) {
  nlohmann::json out = nlohmann::json::array();
  const std::uint32_t n = s.miss_log_count.load(std::memory_order_acquire);
  for (std::uint32_t i = 0; i < n; ++i) {
    const MissRecord& r = s.miss_log[i];
    out.push_back({{"tick", r.tick},
                   {"t_s", static_cast<double>(r.tick) * static_cast<double>(tick_ns) * 1e-9},
                   {"cause", cause_name(r.cause)},
                   {"wakeup_late_us", us(r.wakeup_late_ns)},
                   {"cpu_us", us(r.cpu_ns)},
                   {"preempted_us", us(r.preempted_ns)}});
  }
  return out;
}
}  // namespace

nlohmann::json rt_status_json(const RtStatus& s) {
  return {{"realtime", s.realtime()},         {"sched_fifo", s.fifo}, {"mlockall", s.mlock},   {"affinity", s.affinity},
          {"cpu_dma_latency", s.dma_latency}, {"cpu", s.cpu},         {"problems", s.problems}};
}

std::string format_table(const Executive& ex) {
  std::string out;
  out += fmt::format("Executive statistics: tick {:.3f} ms, elapsed {:.3f} s, {}\n",
                     static_cast<double>(ex.options().tick_ns) / 1e6, static_cast<double>(ex.elapsed_ns()) / 1e9,
                     ex.options().clock == ClockKind::kVirtual ? "virtual clock"
                     : ex.rt_status().realtime() ? fmt::format("real time (SCHED_FIFO, CPU {})", ex.rt_status().cpu)
                                                 : "NOT real time");
  out += "--- times in microseconds; response = finish - intended release; wake-up = start - intended release ---\n";
  out += fmt::format("{:<11}{:>4}{:>9}{:>9}{:>7}{:>6}{:>6}  {:>22}  {:>29}  {:>17}\n", "TASK", "PRI", "PERIOD", "COUNT",
                     "MISSED", "SKIP", "LATE", "CPU min/avg/max", "RESPONSE min/avg/p99/max", "WAKE-UP p50/p99/max");
  for (const TaskReport& r : ex.reports()) {
    const TaskStats& s = *r.stats;
    out += fmt::format(
        "{:<11}{:>4}{:>9.1f}{:>9}{:>7}{:>6}{:>6}  {:>6.1f}/{:>6.1f}/{:>7.1f}  {:>6.1f}/{:>6.1f}/{:>6.0f}/{:>7.1f}  "
        "{:>5.0f}/{:>5.0f}/{:>5.0f}\n",
        r.name, r.priority, us(r.period_ns), s.releases.load(), s.deadline_misses.load(), s.skipped_releases.load(),
        s.late_releases.load(), us(s.cpu.min_or_zero()), us(s.cpu.mean()), us(s.cpu.max), us(s.response.min_or_zero()),
        us(s.response.mean()), s.response_hist.percentile_us(0.99), us(s.response.max),
        s.wakeup_hist.percentile_us(0.50), s.wakeup_hist.percentile_us(0.99), us(s.wakeup_max_ns.load()));
    const std::uint64_t misses = s.deadline_misses.load();
    if (misses > 0) {
      out += fmt::format("{:<11}   misses by cause: late wake-up {}, long step {}, preempted {}, backlog {}\n", "",
                         s.misses_by(MissCause::kLateWakeup), s.misses_by(MissCause::kLongStep),
                         s.misses_by(MissCause::kPreempted), s.misses_by(MissCause::kBacklog));
      // The worst logged one, so the reader sees the size of the problem.
      const std::uint32_t n = s.miss_log_count.load(std::memory_order_acquire);
      std::uint32_t worst = 0;
      for (std::uint32_t i = 1; i < n; ++i) {
        const auto total = [&](std::uint32_t k) {
          return s.miss_log[k].wakeup_late_ns + s.miss_log[k].cpu_ns + s.miss_log[k].preempted_ns;
        };
        if (total(i) > total(worst)) worst = i;
      }
      if (n > 0) {
        const MissRecord& w = s.miss_log[worst];
        out += fmt::format(
            "{:<11}   worst of the first {}: tick {} (t = {:.3f} s), {}: woke {:.0f} us late, ran {:.0f} us, "
            "preempted {:.0f} us (every one in the JSON report)\n",
            "", n, w.tick, static_cast<double>(w.tick) * static_cast<double>(ex.options().tick_ns) * 1e-9,
            cause_name(w.cause), us(w.wakeup_late_ns), us(w.cpu_ns), us(w.preempted_ns));
      }
    }
  }
  if (ex.options().clock == ClockKind::kReal && !ex.rt_status().realtime()) {
    for (const auto& p : ex.rt_status().problems) out += fmt::format("WARNING: {}\n", p);
  }
  return out;
}

nlohmann::json to_json(const Executive& ex, bool with_histograms) {
  nlohmann::json tasks = nlohmann::json::array();
  for (const TaskReport& r : ex.reports()) {
    const TaskStats& s = *r.stats;
    nlohmann::json t = {
        {"name", r.name},
        {"divisor", r.divisor},
        {"offset", r.offset},
        {"period_us", us(r.period_ns)},
        {"budget_us", r.budget_us},
        {"priority", r.priority},
        {"overrun_policy", std::string(to_string(r.policy))},
        {"releases", s.releases.load()},
        {"deadline_misses", s.deadline_misses.load()},
        {"deadline_misses_by_cause",
         {{"late_wakeup", s.misses_by(MissCause::kLateWakeup)},
          {"long_step", s.misses_by(MissCause::kLongStep)},
          {"preempted", s.misses_by(MissCause::kPreempted)},
          {"backlog", s.misses_by(MissCause::kBacklog)}}},
        {"misses", miss_list(s, ex.options().tick_ns)},
        {"skipped_releases", s.skipped_releases.load()},
        {"late_releases", s.late_releases.load()},
        {"budget_overruns", s.budget_overruns.load()},
        {"cpu_us_min", us(s.cpu.min_or_zero())},
        {"cpu_us_avg", us(s.cpu.mean())},
        {"cpu_us_max", us(s.cpu.max)},
        {"response_us_min", us(s.response.min_or_zero())},
        {"response_us_avg", us(s.response.mean())},
        {"response_us_p99", s.response_hist.percentile_us(0.99)},
        {"response_us_max", us(s.response.max)},
        {"wakeup_latency_us_p50", s.wakeup_hist.percentile_us(0.50)},
        {"wakeup_latency_us_p99", s.wakeup_hist.percentile_us(0.99)},
        {"wakeup_latency_us_p999", s.wakeup_hist.percentile_us(0.999)},
        {"wakeup_latency_us_max", us(s.wakeup_max_ns.load())},
        {"wakeup_samples", s.wakeup_hist.count()},
        {"wakeup_overflows", s.wakeup_hist.overflow()},
    };
    if (with_histograms) {
      nlohmann::json bins = nlohmann::json::array();
      for (std::size_t b = 0; b < kHistogramBins; ++b) {
        if (const auto c = s.wakeup_hist.bin(b); c != 0) bins.push_back({b, c});
      }
      t["wakeup_histogram_us"] = std::move(bins);
    }
    tasks.push_back(std::move(t));
  }
  const bool virt = ex.options().clock == ClockKind::kVirtual;
  return {{"realtime", !virt && ex.rt_status().realtime()},
          {"clock", virt ? "virtual" : "real"},
          {"job_timing", ex.options().job_timing == JobTiming::kThreadCpu ? "thread-cpu" : "wall"},
          {"tick_us", us(ex.options().tick_ns)},
          {"elapsed_s", static_cast<double>(ex.elapsed_ns()) / 1e9},
          {"rt", rt_status_json(ex.rt_status())},
          {"tasks", std::move(tasks)}};
}

}  // namespace hsim::rt
