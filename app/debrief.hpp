#pragma once
// index.html of a run's report folder: the debrief page. The mission's
// result and touchdown, the plots, the instructor's commands with their
// simulated times, and the event log (events.jsonl) as a table, with links to
// the data files and to latency.html (tools/latency/report writes it into the
// same folder). Opens from the disk in any browser: no script, no server.
#include <string>

#include <nlohmann/json.hpp>

namespace hsim::app {

// Writes `dir`/index.html from the final summary and `dir`/events.jsonl (if
// there). Throws std::runtime_error naming the file if it cannot write.
void write_debrief_page(const std::string& dir, const nlohmann::json& summary);

}  // namespace hsim::app
