#pragma once
// The report directory of `hsim run`: summary.json, the time history CSV and
// PNG plots in the manner of the reference paper's figures 12-21.
#include <ostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "rt/executive.hpp"
#include "load_setup.hpp"

namespace hsim::app {

// reports/<name>-<YYYYmmdd-HHMMSS>: the default directory of a report.
std::string timestamped_report_dir(const std::string& name);

// CPU time the operating system charged to the process (all its threads:
// the tasks, the recorder, the I/O threads), user and system.
struct RunCpu {
  double user_s = 0.0;
  double system_s = 0.0;
  double wall_s = 0.0;
  double sim_s = 0.0;  // simulated time covered (ticks run x dt)
  double cpu_s() const noexcept { return user_s + system_s; }
};

struct CpuClock {
  double user_s = 0.0;
  double system_s = 0.0;
  double wall_s = 0.0;
  static CpuClock now() noexcept;
  RunCpu operator-(const CpuClock& earlier) const noexcept {
    return {user_s - earlier.user_s, system_s - earlier.system_s, wall_s - earlier.wall_s, 0.0};
  }
};

// `extra`: more top-level sections for summary.json (e.g. "inceptors").
nlohmann::json write_run_report(const std::string& dir, const LoadedSetup& setup, const tasks::Simulation& sim,
                                const rt::Executive& ex, bool interrupted, bool plots, const RunCpu& cpu,
                                const nlohmann::json& extra = nlohmann::json::object());

// latency.png (stick-to-display and input age histograms) and tasks.png
// (response time per task) in `dir`; returns the plot errors ("" if none).
// `source_names`: the rig's device names, for the input age per source.
std::string write_latency_plots(const std::string& dir, const tasks::Simulation& sim, const rt::Executive& ex,
                                const std::vector<std::string>& source_names);

void print_run_summary(std::ostream& os, const nlohmann::json& summary, const rt::Executive& ex);

}  // namespace hsim::app
