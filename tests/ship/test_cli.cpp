// `hsim sea ... --json`: the keys the issue lists, and figures that hang
// together (Hs seen by the ship near the table's 3.25 m, quiescent periods
// inside the time within limits).
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include <nlohmann/json.hpp>

TEST(HsimSea, JsonReportHasTheListedKeys) {
  const std::string cmd =
      std::string(HSIM_BINARY) +
      " sea --sea-state 5 --ship-speed-kt 12 --wave-heading-deg 150 --duration-s 300 --seed 7 --dt-s 0.02 --json";
  FILE* p = popen(cmd.c_str(), "r");
  ASSERT_NE(p, nullptr);
  std::string out;
  char buf[4096];
  std::size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
  ASSERT_EQ(pclose(p), 0) << out;
  const nlohmann::json j = nlohmann::json::parse(out);
  for (const char* k : {"hs_m_estimated", "roll_deg_rms", "roll_deg_max", "pitch_deg_rms", "pitch_deg_max",
                        "heave_m_rms", "heave_rate_mps_max", "time_within_limits_frac", "quiescent_periods"})
    EXPECT_TRUE(j.contains(k)) << k;
  // 5 min is a short record: Hs within 15% of Bales' SS5 mean 3.25 m.
  EXPECT_NEAR(j["hs_m_estimated"].get<double>(), 3.25, 0.15 * 3.25);
  EXPECT_GE(j["roll_deg_max"].get<double>(), j["roll_deg_rms"].get<double>());
  double quiet = 0.0;
  for (const auto& q : j["quiescent_periods"]) {
    EXPECT_GE(q["duration_s"].get<double>(), j["limits"]["min_quiescent_s"].get<double>());
    quiet += q["duration_s"].get<double>();
  }
  EXPECT_LE(quiet, j["time_within_limits_frac"].get<double>() * 300.0 + 1e-6);
}
