#pragma once
// Startup schedulability analysis of a fixed-priority task set with implicit
// deadlines: the Liu & Layland utilisation bound (sufficient) and exact
// response-time analysis R_i = C_i + sum_{j in hp(i)} ceil(R_i / T_j) C_j
// (Joseph & Pandya 1986; Audsley et al. 1993).
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "rt/task_table.hpp"

namespace hsim::rt {

struct AnalysisTask {
  std::string name;
  std::int64_t period_ns = 0;
  std::int64_t deadline_ns = 0;  // == period for implicit deadlines
  std::int64_t wcet_ns = 0;
  int priority = 0;  // larger = higher
};

struct TaskVerdict {
  std::string name;
  double utilisation = 0.0;
  std::int64_t response_ns = 0;  // -1 when the iteration exceeded the deadline
  std::int64_t deadline_ns = 0;
  bool meets_deadline = false;
};

struct SchedulabilityReport {
  double utilisation = 0.0;
  double liu_layland_bound = 0.0;
  bool passes_liu_layland = false;
  bool schedulable = false;        // exact (response-time analysis)
  std::vector<TaskVerdict> tasks;  // in input order

  // Multi-line human explanation naming each task's utilisation and
  // response time against its deadline.
  std::string explain() const;
};

double liu_layland_bound(std::size_t n) noexcept;

SchedulabilityReport analyse(std::span<const AnalysisTask> tasks);

// From a declared table and its base tick.
std::vector<AnalysisTask> analysis_tasks(std::span<const TaskSpec> table, std::int64_t tick_ns);

}  // namespace hsim::rt
