// The campaign and its directory: the spec with the overrides, the run list, the fingerprint.
#include <filesystem>
#include <stdexcept>

#include <fmt/format.h>

#include "campaign/campaign.hpp"
#include "campaign/detail.hpp"
#include "config/scenario_config.hpp"
#include "config/scenario_inputs.hpp"
#include "config/toml_reader.hpp"

namespace hsim::app {

using namespace campaign_detail;

// ------------------------------------------------------------- public API
Campaign prepare_campaign(const CampaignRequest& req) {
  Campaign c;
  c.spec = config::load_campaign(req.spec_path.empty() ? config::default_campaign_path() : req.spec_path);
  if (req.runs) c.spec.runs_per_point = *req.runs;
  if (req.duration_s) c.spec.duration_s = *req.duration_s;
  if (req.seed) c.spec.seed = *req.seed;
  c.runs = config::expand_campaign(c.spec);
  ojson canon;
  for (const std::string& f : config::scenario_input_files(config::load_scenario(c.spec.scenario, c.spec.set))) {
    c.inputs.emplace_back(f, fnv1a_hex(read_text(f)));
    canon["inputs"].push_back({c.inputs.back().first, c.inputs.back().second});
  }
  canon["set"] = c.spec.set;
  canon["duration_s"] = c.spec.duration_s;
  canon["visual"] = c.spec.visual;
  canon["history"] = c.spec.history;
  ojson runs = ojson::array();
  for (const auto& r : c.runs) runs.push_back(r.overrides());
  canon["runs"] = runs;
  ojson metrics = ojson::array();
  for (const auto& m : c.spec.metrics) metrics.push_back({m.name, m.path});
  canon["metrics"] = metrics;
  canon["success"] = c.spec.success_results;
  for (const auto& l : c.spec.success_limits) canon["limits"].push_back({l.column, l.min, l.max});
  c.fingerprint = fnv1a_hex(canon.dump());
  return c;
}

void init_campaign_dir(const Campaign& c, const CampaignRequest& req) {
  const std::string& dir = req.out_dir;
  fs::create_directories(dir + "/runs");
  const std::string meta = dir + "/campaign.json";
  if (fs::exists(meta)) {
    const nlohmann::json j = nlohmann::json::parse(read_text(meta));
    if (j.value("fingerprint", "") != c.fingerprint) {
      const std::string changed = changed_inputs(j, c);
      if (!changed.empty() && j.value("name", "") == c.spec.name) {
        throw std::runtime_error(
            fmt::format("{}: the files the scenario flies from changed since the campaign started ({}): "
                        "its rows would mix two setups; choose another --out, or remove it",
                        dir, changed));
      }
      throw std::runtime_error(
          fmt::format("{} holds another campaign ('{}', fingerprint {}; this one is '{}', {}): "
                      "choose another --out, or remove it",
                      dir, j.value("name", "?"), j.value("fingerprint", "?"), c.spec.name, c.fingerprint));
    }
    return;
  }
  if (!fs::exists(dir + "/spec.toml")) write_atomically(dir + "/spec.toml", read_text(c.spec.path));
  ojson j;
  j["name"] = c.spec.name;
  j["description"] = c.spec.description;
  j["fingerprint"] = c.fingerprint;
  j["spec_file"] = "spec.toml";
  j["spec_source"] = fs::absolute(c.spec.path).string();
  j["runs_per_point"] = c.spec.runs_per_point;
  j["duration_s"] = c.spec.duration_s;
  j["seed"] = c.spec.seed;
  j["runs"] = c.runs.size();
  for (const auto& [file, hash] : c.inputs) j["inputs"].push_back({{"file", file}, {"fnv1a", hash}});
  write_atomically(meta, j.dump(2) + "\n");
}

}  // namespace hsim::app
