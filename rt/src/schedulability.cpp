#include "rt/schedulability.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <fmt/format.h>

namespace hsim::rt {

double liu_layland_bound(std::size_t n) noexcept {
  if (n == 0) return 1.0;
  const double nn = static_cast<double>(n);
  return nn * (std::pow(2.0, 1.0 / nn) - 1.0);
}

namespace {
std::int64_t ceil_div(std::int64_t a, std::int64_t b) { return (a + b - 1) / b; }
}  // namespace

SchedulabilityReport analyse(std::span<const AnalysisTask> tasks) {
  SchedulabilityReport rep;
  rep.liu_layland_bound = liu_layland_bound(tasks.size());
  rep.tasks.resize(tasks.size());
  for (std::size_t i = 0; i < tasks.size(); ++i) {
    const AnalysisTask& t = tasks[i];
    TaskVerdict& v = rep.tasks[i];
    v.name = t.name;
    v.deadline_ns = t.deadline_ns > 0 ? t.deadline_ns : t.period_ns;
    v.utilisation = static_cast<double>(t.wcet_ns) / static_cast<double>(t.period_ns);
    rep.utilisation += v.utilisation;
  }
  rep.passes_liu_layland = rep.utilisation <= rep.liu_layland_bound + 1e-12;

  rep.schedulable = true;
  for (std::size_t i = 0; i < tasks.size(); ++i) {
    TaskVerdict& v = rep.tasks[i];
    // Higher priority: strictly larger priority, or equal priority earlier in
    // the list (SCHED_FIFO within one priority is FIFO; we never assign ties).
    std::int64_t r = tasks[i].wcet_ns;
    for (;;) {
      std::int64_t next = tasks[i].wcet_ns;
      for (std::size_t j = 0; j < tasks.size(); ++j) {
        if (j == i) continue;
        const bool higher = tasks[j].priority > tasks[i].priority || (tasks[j].priority == tasks[i].priority && j < i);
        if (higher) next += ceil_div(r, tasks[j].period_ns) * tasks[j].wcet_ns;
      }
      if (next == r) break;
      r = next;
      if (r > v.deadline_ns) break;
    }
    v.response_ns = r;
    v.meets_deadline = r <= v.deadline_ns;
    rep.schedulable = rep.schedulable && v.meets_deadline;
  }
  return rep;
}

std::string SchedulabilityReport::explain() const {
  std::string out = fmt::format(
      "total utilisation {:.3f} (Liu & Layland bound for {} tasks: {:.3f}, {}); "
      "response-time analysis: {}\n",
      utilisation, tasks.size(), liu_layland_bound, passes_liu_layland ? "met" : "exceeded",
      schedulable ? "schedulable" : "NOT schedulable");
  for (const TaskVerdict& v : tasks) {
    out += fmt::format("  {:<12} U = {:.3f}  R = {:>9.1f} us  D = {:>9.1f} us  {}\n", v.name, v.utilisation,
                       static_cast<double>(v.response_ns) / 1e3, static_cast<double>(v.deadline_ns) / 1e3,
                       v.meets_deadline ? "ok" : (v.response_ns > v.deadline_ns ? "MISSES (R > D)" : "MISSES"));
  }
  return out;
}

std::vector<AnalysisTask> analysis_tasks(std::span<const TaskSpec> table, std::int64_t tick_ns) {
  std::vector<AnalysisTask> out;
  out.reserve(table.size());
  for (std::size_t i = 0; i < table.size(); ++i) {
    AnalysisTask a;
    a.name = std::string(table[i].name);
    a.period_ns = tick_ns * table[i].divisor;
    a.deadline_ns = a.period_ns;
    a.wcet_ns = static_cast<std::int64_t>(table[i].budget_us) * 1000;
    a.priority = priority_of(table, i);
    out.push_back(std::move(a));
  }
  return out;
}

}  // namespace hsim::rt
