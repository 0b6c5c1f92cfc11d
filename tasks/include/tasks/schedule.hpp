#pragma once
// The simulator's schedule, readable in one table: every task the simulation
// can run, with its rate (divisor of the base tick dt = 2 pi / (N_dt Omega_N)
// = 2.600 ms for the AW101-class rotor), offset, time budget, overrun policy,
// and whether the scenario or the rig file decides its presence and its
// divisor. Simulation::schedule() turns it into the executive's rows: each
// row keyed by its TaskId, never by position.
#include <array>
#include <cstddef>
#include <cstdint>

#include "rt/task_table.hpp"

namespace hsim::tasks {

using rt::OverrunPolicy;

enum class TaskId : std::uint8_t { kDynamics, kSas, kVisual, kAutopilot, kMotion, kLoading };
inline constexpr std::size_t kTaskCount = 6;

// Where a row's presence and divisor come from.
enum class Presence : std::uint8_t {
  kAlways,
  kVisual,   // a visual destination is configured; divisor from the rig's [visual] (default 6)
  kMotion,   // the rig file has [motion]; divisor from [motion] divisor (1..6)
  kLoading,  // the rig file has [loading]; divisor from the [loading.link] rate
};

struct ScheduleRow {
  TaskId id;
  rt::TaskSpec spec;  // the divisor is the default where `present` says it is configured
  Presence present;
};

// SAS and autopilot run at odd ticks, the visual task at even ones (multiples
// of 6), so nothing of higher priority runs between the dynamics step and the
// visual send of the same tick: the stick-to-display path is the dynamics
// step plus the send. The rig tasks at the default divisor 2 run after the
// SAS on odd ticks, off that path. Priorities are rate-monotonic, ties by
// row order (rt/task_table.hpp), so the order of the rows matters.
inline constexpr std::array<ScheduleRow, kTaskCount> kSchedule{{
    //  id                   name        divisor offset budget_us  policy                      present
    {TaskId::kDynamics,  {"dynamics",       1,     0,     400,   OverrunPolicy::kRunLate},      Presence::kAlways},
    {TaskId::kSas,       {"sas",            2,     1,     100,   OverrunPolicy::kSkipToLatest}, Presence::kAlways},
    {TaskId::kVisual,    {"visual",         6,     0,     300,   OverrunPolicy::kSkipToLatest}, Presence::kVisual},
    {TaskId::kAutopilot, {"autopilot",      8,     5,     300,   OverrunPolicy::kSkipToLatest}, Presence::kAlways},
    {TaskId::kMotion,    {"motion",         2,     1,     100,   OverrunPolicy::kSkipToLatest}, Presence::kMotion},
    {TaskId::kLoading,   {"loading",        2,     1,     100,   OverrunPolicy::kSkipToLatest}, Presence::kLoading},
}};

constexpr std::array<rt::TaskSpec, kTaskCount> schedule_specs() {
  std::array<rt::TaskSpec, kTaskCount> s{};
  for (std::size_t i = 0; i < kTaskCount; ++i) s[i] = kSchedule[i].spec;
  return s;
}

// The simulation's own tasks without the rig's (dynamics, sas, visual,
// autopilot), in row order: the table `hsim exec-test` and `hsim
// visual-check` load with synthetic jobs.
constexpr std::array<rt::TaskSpec, 4> flight_task_specs() {
  std::array<rt::TaskSpec, 4> s{};
  std::size_t n = 0;
  for (const ScheduleRow& r : kSchedule) {
    if (r.present == Presence::kAlways || r.present == Presence::kVisual) s[n++] = r.spec;
  }
  return s;
}

constexpr bool rows_in_id_order() {
  for (std::size_t i = 0; i < kTaskCount; ++i) {
    if (static_cast<std::size_t>(kSchedule[i].id) != i) return false;
  }
  return true;
}

constexpr const ScheduleRow& schedule_row(TaskId id) { return kSchedule[static_cast<std::size_t>(id)]; }

static_assert(rows_in_id_order(), "kSchedule[i].id == i, so a row is found by its id");
static_assert(rt::table_is_valid(schedule_specs()));
static_assert(rt::priority_of(schedule_specs(), 0) == rt::kTopPriority, "dynamics must have the highest priority");
static_assert(rt::priority_of(schedule_specs(), 0) > rt::priority_of(schedule_specs(), 1) &&
                  rt::priority_of(schedule_specs(), 1) > rt::priority_of(schedule_specs(), 2) &&
                  rt::priority_of(schedule_specs(), 2) > rt::priority_of(schedule_specs(), 3),
              "rate-monotonic order of the simulation's own tasks");

}  // namespace hsim::tasks
