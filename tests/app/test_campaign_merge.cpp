// The campaign's merge (app/campaign) as a unit: rows.json files of a
// campaign directory, some missing and one failed, into rows.csv (the union
// of the columns, in first-seen order, quoted where a cell needs it) and
// summary.json (counts, the CPU time's mean, standard deviation and 97.5th
// percentile).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "campaign/campaign.hpp"
#include "campaign/detail.hpp"

namespace hsim::app {
namespace {

namespace fs = std::filesystem;

std::string read(const fs::path& p) {
  std::ifstream f(p);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

TEST(CampaignMerge, RowsOfTheDirectoryBecomeTheTableAndTheSummary) {
  const fs::path dir = fs::temp_directory_path() / ("hsim-merge-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  CampaignRequest req;
  req.spec_path = std::string(HSIM_SOURCE_DIR) + "/config/campaigns/cpu-time-study.toml";
  req.runs = 5;
  req.duration_s = 2.0;
  req.out_dir = dir.string();
  const Campaign c = prepare_campaign(req);
  ASSERT_EQ(c.runs.size(), 5u);
  init_campaign_dir(c, req);
  // Runs 0-2 finished, run 3 failed, run 4 not run.
  const double cpu[] = {1.0, 2.0, 4.0};
  for (std::size_t i = 0; i < 4; ++i) {
    nlohmann::ordered_json row = {{"run", i}, {"status", i < 3 ? "ok" : "failed"}};  // in the order a run writes it
    if (i < 3) {
      row["cpu_s"] = cpu[i];
      row["sim_s"] = 2.0;
      row["success"] = i != 1;
    } else {
      row["error"] = "exit 3, \"timed out\"";
    }
    const fs::path p = campaign_detail::run_dir(dir.string(), c.runs[i]) + "/row.json";
    fs::create_directories(p.parent_path());
    std::ofstream(p) << row.dump();
  }
  const nlohmann::json s = merge_campaign(dir.string(), false);
  EXPECT_EQ(s["runs"], 4);
  EXPECT_EQ(s["planned_runs"], 5);
  EXPECT_EQ(s["missing"], 1);
  EXPECT_EQ(s["failed"], 1);
  EXPECT_EQ(s["successes"], 2);
  EXPECT_DOUBLE_EQ(s["success_rate"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(s["cpu_s_mean"].get<double>(), 7.0 / 3.0);
  const double m = 7.0 / 3.0;
  const double sd = std::sqrt(((1 - m) * (1 - m) + (2 - m) * (2 - m) + (4 - m) * (4 - m)) / 2.0);
  EXPECT_NEAR(s["cpu_s_std"].get<double>(), sd, 1e-12);
  EXPECT_DOUBLE_EQ(s["cpu_s_max"].get<double>(), 4.0);
  const std::string csv = read(dir / "rows.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "run,status,cpu_s,sim_s,success,error");
  EXPECT_NE(csv.find("3,failed,,,,\"exit 3, \"\"timed out\"\"\""), std::string::npos) << csv;
  EXPECT_TRUE(fs::exists(dir / "rows.json"));
  EXPECT_EQ(nlohmann::json::parse(read(dir / "summary.json"))["runs"], 4);
  fs::remove_all(dir);
}

TEST(CampaignMerge, ADirectoryWithoutACampaignIsRefusedByName) {
  try {
    merge_campaign("/nonexistent/hsim-campaign", false);
    FAIL() << "merged a directory that is no campaign";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "/nonexistent/hsim-campaign: not a campaign directory (no campaign.json)");
  }
}

}  // namespace
}  // namespace hsim::app
