// The Slurm jobs: an sbatch array (one shard per task) and a merge job after it.
#include <filesystem>
#include <fstream>

#include <fmt/format.h>

#include "campaign/campaign.hpp"
#include "campaign/detail.hpp"
#include "config/scenario_config.hpp"
#include "config/toml_reader.hpp"

namespace hsim::app {

using namespace campaign_detail;

std::string emit_slurm(const Campaign& c, const CampaignRequest& req, std::uint32_t shards,
                       const std::string& sbatch_options) {
  const std::string dir = fs::absolute(req.out_dir).lexically_normal().string();
  CampaignRequest r = req;
  r.out_dir = dir;
  init_campaign_dir(c, r);
  fs::create_directories(dir + "/slurm");
  const std::string exe = self_exe();
  const std::string common =
      fmt::format("--spec {} --runs {} --duration-s {} --seed {} --out {}", shell_quote(dir + "/spec.toml"),
                  c.spec.runs_per_point, c.spec.duration_s, c.spec.seed, shell_quote(dir));
  std::string extra;
  std::istringstream opts(sbatch_options);
  for (std::string line; std::getline(opts, line);) {
    if (!line.empty()) extra += fmt::format("#SBATCH {}\n", line);
  }
  write_atomically(
      dir + "/slurm/array.sbatch",
      fmt::format("#!/bin/sh\n"
                  "# One shard of the campaign per array task; a shard resumes where it stopped.\n"
                  "#SBATCH --job-name=hsim-{0}\n"
                  "#SBATCH --array=0-{1}\n"
                  "#SBATCH --ntasks=1\n"
                  "#SBATCH --cpus-per-task=1\n"
                  "#SBATCH --output={2}/slurm/shard-%a.out\n"
                  "{3}"
                  "exec {4} campaign {5} --shard \"${{SLURM_ARRAY_TASK_ID}}/{6}\" --jobs 1 --no-progress\n",
                  c.spec.name, shards - 1, dir, extra, shell_quote(exe), common, shards));
  write_atomically(dir + "/slurm/merge.sbatch",
                   fmt::format("#!/bin/sh\n"
                               "# Merges the shards' rows into rows.csv, summary.json and the figures.\n"
                               "#SBATCH --job-name=hsim-{0}-merge\n"
                               "#SBATCH --ntasks=1\n"
                               "#SBATCH --output={1}/slurm/merge.out\n"
                               "{2}"
                               "exec {3} campaign merge {4} --json\n",
                               c.spec.name, dir, extra, shell_quote(exe), shell_quote(dir)));
  const std::string submit = dir + "/slurm/submit.sh";
  write_atomically(submit, fmt::format("#!/bin/sh\n"
                                       "# Submits the array job and the merge job that runs after it.\n"
                                       "set -e\n"
                                       "cd {0}/slurm\n"
                                       "array=$(sbatch --parsable array.sbatch)\n"
                                       "array=${{array%%;*}}\n"
                                       "merge=$(sbatch --parsable --dependency=afterany:$array merge.sbatch)\n"
                                       "merge=${{merge%%;*}}\n"
                                       "echo \"array job $array ({1} shards), merge job $merge\"\n"
                                       "echo \"$array $merge\" > {0}/slurm/jobs\n",
                                       shell_quote(dir), shards));
  fs::permissions(submit, fs::perms::owner_exec | fs::perms::group_exec | fs::perms::others_exec,
                  fs::perm_options::add);
  return submit;
}

}  // namespace hsim::app
