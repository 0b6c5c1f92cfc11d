// The campaign spec reader and its run list: the list is a pure function of
// the spec and the seed (the basis of identical rows locally, sharded and
// through Slurm), and a bad spec names its file, line and key.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>

#include "config/campaign_config.hpp"
#include "config/toml_reader.hpp"

namespace hsim::config {
namespace {

std::string write_spec(const std::string& name, const std::string& body) {
  const std::string path = (std::filesystem::temp_directory_path() / ("hsim-campaign-test-" + name + ".toml")).string();
  std::ofstream(path) << body;
  return path;
}

const char* kHeader =
    "[campaign]\n"
    "name = \"t\"\n"
    "scenario = \"scenarios/port-quarter-12kt.toml\"\n";

TEST(CampaignSpec, DefaultIsThePapersCpuStudy) {
  // Reference paper: 100 runs of 30 s, random trim speed 0-140 kt and heading.
  const CampaignSpec s = load_campaign(default_campaign_path());
  EXPECT_EQ(s.runs_per_point, 100U);
  EXPECT_DOUBLE_EQ(s.duration_s, 30.0);
  ASSERT_EQ(s.parameters.size(), 2U);
  EXPECT_EQ(s.parameters[0].key, "mission.start_speed_kt");
  EXPECT_TRUE(s.parameters[0].random());
  EXPECT_DOUBLE_EQ(s.parameters[0].min, 0.0);
  EXPECT_DOUBLE_EQ(s.parameters[0].max, 140.0);
  const auto runs = expand_campaign(s);
  ASSERT_EQ(runs.size(), 100U);
  double lo = 1e9, hi = -1e9;
  std::set<std::string> distinct;
  for (const auto& r : runs) {
    const double v = std::stod(r.params[0].second);
    lo = std::min(lo, v);
    hi = std::max(hi, v);
    distinct.insert(r.params[0].second);
    const double h = std::stod(r.params[1].second);
    EXPECT_GE(h, 0.0);
    EXPECT_LT(h, 360.0);
  }
  EXPECT_GE(lo, 0.0);
  EXPECT_LT(hi, 140.0);
  EXPECT_EQ(distinct.size(), 100U);
  // 100 uniform draws over 0-140 cover most of the range (P(max < 120) = (120/140)^100 ~ 2e-7).
  EXPECT_LT(lo, 20.0);
  EXPECT_GT(hi, 120.0);
}

TEST(CampaignSpec, RunsDependOnTheirIndexAndSeedOnly) {
  CampaignSpec s = load_campaign(default_campaign_path());
  const auto a = expand_campaign(s);
  const auto b = expand_campaign(s);
  s.runs_per_point = 10;
  const auto first10 = expand_campaign(s);
  ASSERT_EQ(first10.size(), 10U);
  for (std::size_t i = 0; i < 10; ++i) {
    EXPECT_EQ(a[i].params, b[i].params);
    EXPECT_EQ(a[i].params, first10[i].params) << "run " << i << " must not depend on how many runs there are";
    EXPECT_EQ(a[i].id, first10[i].id);
  }
  s.seed = 2;
  const auto other = expand_campaign(s);
  EXPECT_NE(other[0].params, first10[0].params);
}

TEST(CampaignSpec, UniformDrawIsUniform) {
  // Mean 1/2 and variance 1/12 of U[0,1): 200,000 draws, standard error of
  // the mean 0.00065, so 0.003 is more than 4 standard errors.
  double sum = 0.0, sum2 = 0.0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double u = campaign_uniform(7, static_cast<std::uint64_t>(i), 1);
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
    sum2 += u * u;
  }
  const double mean = sum / n;
  EXPECT_NEAR(mean, 0.5, 0.003);
  EXPECT_NEAR(sum2 / n - mean * mean, 1.0 / 12.0, 0.002);
  EXPECT_NE(campaign_uniform(7, 3, 0), campaign_uniform(7, 3, 1));
}

TEST(CampaignSpec, GridIsTheCartesianProductFirstAxisSlowest) {
  const std::string p =
      write_spec("grid", std::string(kHeader) +
                             "runs = 2\n"
                             "[[parameter]]\nkey = \"wind.from_deg\"\nfrom = 0\nto = 315\nstep = 45\n"
                             "[[parameter]]\nkey = \"mission.approach\"\nvalues = [\"stern\", \"port-quarter\"]\n"
                             "[[parameter]]\nkey = \"scenario.seed\"\nmin = 1\nmax = 1000\ninteger = true\n");
  const CampaignSpec s = load_campaign(p);
  ASSERT_EQ(s.parameters[0].values.size(), 8U);  // 0, 45, ..., 315 inclusive
  EXPECT_EQ(s.parameters[0].values.back(), "315");
  const auto runs = expand_campaign(s);
  ASSERT_EQ(runs.size(), 8U * 2U * 2U);
  EXPECT_EQ(runs[0].params[0].second, "0");
  EXPECT_EQ(runs[0].params[1].second, "\"stern\"");
  EXPECT_EQ(runs[1].params[1].second, "\"stern\"");  // runs = 2 per point
  EXPECT_EQ(runs[2].params[1].second, "\"port-quarter\"");
  EXPECT_EQ(runs[4].params[0].second, "45");
  EXPECT_NE(runs[0].params[2].second, runs[1].params[2].second);  // drawn per run
  for (const auto& r : runs) {
    const long long seed = std::stoll(r.params[2].second);
    EXPECT_GE(seed, 1);
    EXPECT_LT(seed, 1000);
    EXPECT_EQ(r.overrides().size(), 3U);
  }
  EXPECT_EQ(runs[5].overrides()[0], "wind.from_deg=45");
}

TEST(CampaignSpec, ErrorsNameFileLineAndKey) {
  auto message = [](const std::string& name, const std::string& body) {
    const std::string p = write_spec(name, body);
    try {
      (void)load_campaign(p);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  // An unknown key.
  std::string m = message("unknown", std::string(kHeader) + "rnus = 3\n");
  EXPECT_NE(m.find("hsim-campaign-test-unknown.toml:4"), std::string::npos) << m;
  EXPECT_NE(m.find("rnus"), std::string::npos) << m;
  // A parameter the scenario does not have.
  m = message("badkey", std::string(kHeader) + "\n[[parameter]]\nkey = \"wind.spede_kt\"\nvalues = [1, 2]\n");
  EXPECT_NE(m.find("hsim-campaign-test-badkey.toml:6"), std::string::npos) << m;
  EXPECT_NE(m.find("spede"), std::string::npos) << m;
  // A value the scenario refuses (sea state out of its table).
  m = message("badvalue", std::string(kHeader) + "[[parameter]]\nkey = \"sea.sea_state\"\nvalues = [5, 42]\n");
  EXPECT_NE(m.find("sea.sea_state=42"), std::string::npos) << m;
  // Two ways of giving one parameter.
  m = message("both",
              std::string(kHeader) + "[[parameter]]\nkey = \"wind.speed_kt\"\nvalues = [1]\nmin = 0\nmax = 3\n");
  EXPECT_NE(m.find("exactly one of"), std::string::npos) << m;
  // A map over something that is not varied.
  m = message("map", std::string(kHeader) +
                         "[[parameter]]\nkey = \"wind.speed_kt\"\nvalues = [1]\n[map]\nangle = "
                         "\"wind.from_deg\"\nradius = \"wind.speed_kt\"\n");
  EXPECT_NE(m.find("map.angle"), std::string::npos) << m;
  // A missing scenario.
  m = message("noscenario", "[campaign]\nname = \"t\"\nscenario = \"scenarios/nope.toml\"\n");
  EXPECT_NE(m.find("campaign.scenario"), std::string::npos) << m;
}

TEST(CampaignSpec, Shards) {
  std::uint32_t i = 0, n = 0;
  EXPECT_TRUE(parse_shard("0/1", i, n));
  EXPECT_TRUE(parse_shard("3/4", i, n));
  EXPECT_EQ(i, 3U);
  EXPECT_EQ(n, 4U);
  EXPECT_FALSE(parse_shard("4/4", i, n));
  EXPECT_FALSE(parse_shard("1/0", i, n));
  EXPECT_FALSE(parse_shard("1-4", i, n));
  EXPECT_FALSE(parse_shard("a/4", i, n));
  EXPECT_FALSE(parse_shard("1/4x", i, n));
}

}  // namespace
}  // namespace hsim::config
