#pragma once
// Executive statistics as a human table (in the spirit of RTEMS
// rtems_rate_monotonic_report_statistics) and as JSON.
#include <string>

#include <nlohmann/json.hpp>

#include "rt/executive.hpp"

namespace hsim::rt {

std::string format_table(const Executive& ex);

// "late_wakeup", "long_step", "preempted", "backlog".
const char* cause_name(MissCause c) noexcept;

// {"realtime": bool, "rt": {...}, "tick_us": ..., "tasks": [...]}. Each task
// entry has name, period_us, priority, releases, deadline_misses, cpu_us_*,
// response_us_*, wakeup_latency_us_*; `with_histograms` adds the wake-up
// histogram as [[us, count], ...] (non-zero bins only) plus its overflow.
nlohmann::json to_json(const Executive& ex, bool with_histograms = false);

nlohmann::json rt_status_json(const RtStatus& s);

}  // namespace hsim::rt
