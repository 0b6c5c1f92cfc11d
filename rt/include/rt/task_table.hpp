#pragma once
// The declared schedule: one constexpr table, priorities assigned
// rate-monotonically (shorter period = higher priority, ties by table order).
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

namespace hsim::rt {

enum class OverrunPolicy : std::uint8_t {
  // No release is ever dropped: a late job runs as soon as its predecessor
  // ends, and every late release is counted. For the dynamics task, so that
  // simulated time advances exactly one dt per release.
  kRunLate,
  // When the task falls behind, older releases are skipped and it runs the
  // newest one; skipped releases are counted. For output tasks.
  kSkipToLatest,
};

std::string_view to_string(OverrunPolicy p) noexcept;

struct TaskSpec {
  std::string_view name;
  std::uint32_t divisor = 1;    // period = divisor * base tick
  std::uint32_t offset = 0;     // first release at tick `offset` (< divisor)
  std::uint32_t budget_us = 0;  // declared worst-case execution time
  OverrunPolicy policy = OverrunPolicy::kRunLate;
};

// SCHED_FIFO priorities: the highest-rate task gets kTopPriority, each
// following task in rate-monotonic order one less.
inline constexpr int kTopPriority = 80;
inline constexpr std::size_t kMaxTasks = 16;

// Rank of each task in rate-monotonic order (0 = highest priority).
constexpr std::array<std::size_t, kMaxTasks> rate_monotonic_rank(std::span<const TaskSpec> tasks) {
  std::array<std::size_t, kMaxTasks> rank{};
  for (std::size_t i = 0; i < tasks.size(); ++i) {
    std::size_t r = 0;
    for (std::size_t j = 0; j < tasks.size(); ++j) {
      if (tasks[j].divisor < tasks[i].divisor || (tasks[j].divisor == tasks[i].divisor && j < i)) ++r;
    }
    rank[i] = r;
  }
  return rank;
}

constexpr int priority_of(std::span<const TaskSpec> tasks, std::size_t index) {
  return kTopPriority - static_cast<int>(rate_monotonic_rank(tasks)[index]);
}

// Structural validity, usable in static_assert on a constexpr table.
constexpr bool table_is_valid(std::span<const TaskSpec> tasks) {
  if (tasks.empty() || tasks.size() > kMaxTasks) return false;
  for (std::size_t i = 0; i < tasks.size(); ++i) {
    const TaskSpec& t = tasks[i];
    if (t.divisor == 0 || t.offset >= t.divisor || t.name.empty()) return false;
    for (std::size_t j = 0; j < i; ++j) {
      if (tasks[j].name == t.name) return false;
    }
  }
  return true;
}

}  // namespace hsim::rt
