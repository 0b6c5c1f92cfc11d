#pragma once
// config/campaigns/*.toml: a batch of `hsim run` runs on the virtual clock.
// A campaign names a base scenario, the parameters it varies (a grid of
// listed values or ranges, and/or uniform random draws), the metrics it
// collects and what counts as a success. The run list is a pure function of
// the spec and the seed, so a campaign split over processes or machines
// produces the same runs.
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace hsim::config {

struct CampaignParameter {
  std::string key;                  // scenario key, section.key (as --set takes it)
  std::vector<std::string> values;  // grid axis: TOML values as text; empty = random draw
  double min = 0.0;                 // random draw: uniform in [min, max)
  double max = 0.0;
  bool integer = false;  // random draw rounded down to an integer
  bool random() const noexcept { return values.empty(); }
};

struct CampaignMetric {
  std::string name;  // column name
  std::string path;  // dotted path into the run's summary.json (mission.touchdown.bounces)
};

struct SuccessLimit {
  std::string column;  // a row column (built-in or a [[metric]] name)
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
};

struct CampaignSpec {
  std::string path;  // the spec file
  std::string name;
  std::string description;
  std::string scenario;              // base scenario, resolved to a path
  std::uint32_t runs_per_point = 1;  // runs at every grid point (random parameters drawn per run)
  double duration_s = 30.0;          // simulated time of every run
  std::uint64_t seed = 1;            // of the random draws
  std::vector<std::string> set;      // fixed overrides applied to every run
  bool visual = false;               // send visual datagrams (off: no image generator in a batch)
  bool history = false;              // keep each run's history.csv
  std::vector<CampaignParameter> parameters;
  std::vector<CampaignMetric> metrics;
  std::vector<std::string> success_results{"landed"};
  std::vector<SuccessLimit> success_limits;
  // The landing-success map: a polar plot, angle and radius keys (parameters).
  std::string map_angle_key;
  std::string map_radius_key;
};

struct CampaignRun {
  std::size_t index = 0;
  std::string id;                                           // run-0007
  std::vector<std::pair<std::string, std::string>> params;  // key, TOML value text
  std::vector<std::string> overrides() const;               // "key=value" for --set
};

CampaignSpec load_campaign(const std::string& path);
std::string default_campaign_path();  // config/campaigns/cpu-time-study.toml

// Grid points (first parameter varies slowest) times runs_per_point; random
// parameters are drawn from (seed, run index, parameter index) alone, so a
// run does not depend on which other runs exist or where they execute.
std::vector<CampaignRun> expand_campaign(const CampaignSpec& spec);

// Shard `i` of `n`: runs whose index % n == i.
bool parse_shard(const std::string& text, std::uint32_t& i, std::uint32_t& n);

// The random draw in [0, 1) of run `run` and parameter `param` under `seed`
// (SplitMix64, Steele et al. 2014), identical on every platform.
double campaign_uniform(std::uint64_t seed, std::uint64_t run, std::uint64_t param) noexcept;

}  // namespace hsim::config
