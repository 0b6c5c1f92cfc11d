// `hsim campaign`: batches of runs on the virtual clock. By default the
// reference paper's CPU-time study (100 runs of 30 s from a random trim
// speed and heading); with --spec, a sweep of scenario parameters with a
// landing-success map. Runs in parallel worker processes, resumes, splits
// into shards, and writes a Slurm array job for more than one machine.
#include <ctime>
#include <filesystem>
#include <iostream>
#include <thread>

#include <fmt/format.h>

#include "campaign/campaign.hpp"
#include "commands.hpp"
#include "run_report.hpp"

namespace hsim::app {
namespace {

struct Options {
  std::string spec;
  std::uint32_t runs = 0;
  double duration_s = 0.0;
  long long seed = -1;
  std::string out;
  unsigned jobs = 0;
  std::string shard;
  std::string emit_slurm;
  std::uint32_t shards = 4;
  std::vector<std::string> sbatch_options;
  bool retry_failed = false;
  bool json = false;
  bool no_progress = false;
  bool no_plots = false;
  std::string merge_dir;
};

CampaignRequest request(const Options& o) {
  CampaignRequest r;
  r.spec_path = o.spec;
  if (o.runs > 0) r.runs = o.runs;
  if (o.duration_s > 0) r.duration_s = o.duration_s;
  if (o.seed >= 0) r.seed = static_cast<std::uint64_t>(o.seed);
  r.out_dir = o.out;
  r.jobs = o.jobs;
  r.retry_failed = o.retry_failed;
  r.progress = !o.no_progress && !o.json;
  r.plots = !o.no_plots;
  return r;
}

void run(const Options& o) {
  CampaignRequest req = request(o);
  if (!o.shard.empty() && !config::parse_shard(o.shard, req.shard, req.shards)) {
    throw std::runtime_error(fmt::format("--shard '{}': expected i/N with 0 <= i < N", o.shard));
  }
  const Campaign c = prepare_campaign(req);
  if (!o.emit_slurm.empty()) {
    if (o.shards == 0) throw std::runtime_error("--shards must be at least 1");
    req.out_dir = o.emit_slurm;
    const std::string submit =
        emit_slurm(c, req, std::min<std::uint32_t>(o.shards, static_cast<std::uint32_t>(c.runs.size())),
                   fmt::format("{}", fmt::join(o.sbatch_options, "\n")));
    std::cout << fmt::format(
        "campaign {} ({} runs) prepared in {}\n  submit:  {}\n  then:    the merge job writes {}/summary.json "
        "(or run: hsim campaign merge {})\n",
        c.spec.name, c.runs.size(), o.emit_slurm, submit, o.emit_slurm, o.emit_slurm);
    return;
  }
  if (req.out_dir.empty()) req.out_dir = timestamped_report_dir("campaign-" + c.spec.name);
  init_campaign_dir(c, req);
  if (!o.json) {
    std::cout
        << fmt::format(
               "hsim campaign: {} ({})\n  {} runs of {:g} s on the virtual clock, seed {}, {} worker(s){}\n  out: {}\n",
               c.spec.name, c.spec.description, c.runs.size(), c.spec.duration_s, c.spec.seed,
               req.jobs > 0 ? req.jobs : std::max(1U, std::thread::hardware_concurrency()),
               req.shards > 1 ? fmt::format(", shard {}/{}", req.shard, req.shards) : "", req.out_dir)
        << std::flush;
  }
  const ExecuteResult r = execute_campaign(c, req);
  if (r.interrupted) {
    std::cerr << fmt::format("hsim campaign: interrupted after {} runs; resume with the same command and --out {}\n",
                             r.already_done + r.finished, req.out_dir);
    exit_code() = 130;
    return;
  }
  if (req.shards > 1) {
    if (o.json) {
      std::cout << nlohmann::json{{"shard", req.shard}, {"shards", req.shards},           {"finished", r.finished},
                                  {"failed", r.failed}, {"already_done", r.already_done}, {"dir", req.out_dir}}
                       .dump(2)
                << "\n";
    } else {
      std::cout << fmt::format(
          "shard {}/{}: {} runs finished now ({} failed), {} were done before; merge with: hsim campaign merge {}\n",
          req.shard, req.shards, r.finished, r.failed, r.already_done, req.out_dir);
    }
    return;
  }
  const nlohmann::json s = merge_campaign(req.out_dir, req.plots);
  if (o.json)
    std::cout << s.dump(2) << "\n";
  else
    print_campaign_summary(std::cout, s);
}

void merge(const Options& o) {
  const nlohmann::json s = merge_campaign(o.merge_dir, !o.no_plots);
  if (o.json)
    std::cout << s.dump(2) << "\n";
  else
    print_campaign_summary(std::cout, s);
  if (s["missing"].get<std::size_t>() > 0) exit_code() = 2;
}

void add_campaign(CLI::App& app) {
  static Options o;
  auto* cmd =
      app.add_subcommand("campaign", "Batches of runs on the virtual clock: CPU-time study, parameter sweeps, Slurm");
  cmd->add_option("--spec", o.spec, "Campaign file (default: config/campaigns/cpu-time-study.toml)");
  cmd->add_option("--runs", o.runs, "Runs (per grid point for a sweep)")->check(CLI::PositiveNumber);
  cmd->add_option("--duration-s", o.duration_s, "Simulated time of each run, s")->check(CLI::PositiveNumber);
  cmd->add_option("--seed", o.seed, "Seed of the random draws")->check(CLI::NonNegativeNumber);
  cmd->add_option("--out", o.out,
                  "Campaign directory (default: reports/campaign-<name>-<time>); an existing one resumes");
  cmd->add_option("--jobs", o.jobs, "Worker processes (default: the machine's CPUs)")->check(CLI::PositiveNumber);
  cmd->add_option("--shard", o.shard, "Run only shard i of N (i/N): runs with index % N == i");
  cmd->add_option("--emit-slurm", o.emit_slurm,
                  "Write an sbatch array job and a merge job into DIR instead of running");
  cmd->add_option("--shards", o.shards, "Array tasks of the Slurm job (default 4)");
  cmd->add_option("--sbatch-option", o.sbatch_options, "Extra #SBATCH line, e.g. --partition=batch (repeatable)");
  cmd->add_flag("--retry-failed", o.retry_failed, "On resume, run the failed runs again");
  cmd->add_flag("--json", o.json, "Print the summary as JSON on stdout");
  cmd->add_flag("--no-progress", o.no_progress, "No progress bar");
  cmd->add_flag("--no-plots", o.no_plots, "Skip the PNG figures");
  auto* m =
      cmd->add_subcommand("merge", "Merge the rows of a campaign directory (shards, Slurm tasks) into its outputs");
  m->add_option("dir", o.merge_dir, "Campaign directory")->required();
  m->add_flag("--json", o.json, "Print the summary as JSON on stdout");
  m->add_flag("--no-plots", o.no_plots, "Skip the PNG figures");
  m->callback([] { merge(o); });
  cmd->callback([cmd, m] {
    if (m->parsed()) return;
    (void)cmd;
    run(o);
  });
}

const Registrar kRegister{"campaign", 15, &add_campaign};
}  // namespace

}  // namespace hsim::app
