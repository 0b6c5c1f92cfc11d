#pragma once
// `hsim campaign`: many `hsim run --fast` runs, each a child process whose
// CPU time the kernel reports (wait4 rusage) and which may fail alone.
//
// A campaign directory holds:
//   campaign.json      what was asked (spec copy, runs, seed, duration) and its fingerprint
//   spec.toml          the spec as it was when the campaign started
//   runs/<id>/         each run's report (summary.json, stderr.log) and row.json
//   rows.csv, rows.json, summary.json, cpu_time.png, success_map.png (after the merge)
// A run is done when its row.json exists (written atomically), so an
// interrupted campaign, a shard or a Slurm array task resumes without
// redoing finished runs, and the merge reads the same files wherever the
// runs executed.
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "config/campaign_config.hpp"

namespace hsim::app {

struct CampaignRequest {
  std::string spec_path;              // empty: the default study
  std::optional<std::uint32_t> runs;  // runs per grid point (the default study has one point)
  std::optional<double> duration_s;
  std::optional<std::uint64_t> seed;
  std::string out_dir;
  unsigned jobs = 0;  // 0: the machine's CPUs
  std::uint32_t shard = 0;
  std::uint32_t shards = 1;
  bool retry_failed = false;
  bool progress = true;
  bool plots = true;
};

// The spec with the command line's overrides applied, and its run list.
struct Campaign {
  config::CampaignSpec spec;
  std::vector<config::CampaignRun> runs;
  std::string fingerprint;  // of everything that decides the rows
  // Every file the scenario flies from (config::scenario_input_files, with the
  // spec's `set` applied) and the FNV-1a of its text: part of the fingerprint,
  // so that a changed aircraft, ship or airwake file is not resumed into rows
  // flown with the old one.
  std::vector<std::pair<std::string, std::string>> inputs;
};

Campaign prepare_campaign(const CampaignRequest& req);

// Creates (or checks, when it exists) the campaign directory: refuses a
// directory that holds a different campaign.
void init_campaign_dir(const Campaign& c, const CampaignRequest& req);

// Runs the pending runs of this shard over `jobs` worker processes. Returns
// the number of runs finished in this call; `interrupted` is set when a
// signal stopped it (the unfinished runs stay pending).
struct ExecuteResult {
  std::size_t finished = 0;
  std::size_t failed = 0;
  std::size_t already_done = 0;
  bool interrupted = false;
};
ExecuteResult execute_campaign(const Campaign& c, const CampaignRequest& req);

// Reads every row.json of the directory (in run order) and writes rows.csv,
// rows.json, summary.json and the figures. Returns the summary.
nlohmann::json merge_campaign(const std::string& dir, bool plots);

// `hsim campaign --emit-slurm DIR`: an sbatch array job (one shard per array
// task) and a merge job that runs after it. Returns the submit script path.
std::string emit_slurm(const Campaign& c, const CampaignRequest& req, std::uint32_t shards,
                       const std::string& sbatch_options);

void print_campaign_summary(std::ostream& os, const nlohmann::json& summary);

}  // namespace hsim::app
