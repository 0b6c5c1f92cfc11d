// history.csv's one column table (tasks/history.hpp): the header and every
// row come from it, each column's unit agrees with its name, and a row is
// written with each column's decimals.
#include <gtest/gtest.h>

#include <cstdio>
#include <map>
#include <string>

#include "tasks/history.hpp"

namespace {
using hsim::tasks::HistoryRow;
using hsim::tasks::kHistoryColumns;

std::string written(const HistoryRow& r) {
  char* buf = nullptr;
  std::size_t len = 0;
  std::FILE* f = open_memstream(&buf, &len);
  r.write_csv(f);
  std::fclose(f);
  std::string s(buf, len);
  std::free(buf);
  return s;
}

static_assert(hsim::tasks::has_history_column("t_s") && !hsim::tasks::has_history_column("t"));

TEST(History, TheHeaderIsTheTablesNamesInOrder) {
  std::string expected;
  for (const auto& c : kHistoryColumns) expected += (expected.empty() ? "" : ",") + std::string(c.name);
  EXPECT_EQ(HistoryRow::csv_header(), expected);
  EXPECT_EQ(kHistoryColumns.front().name, std::string("t_s"));
  EXPECT_EQ(kHistoryColumns.size(), 58u);
}

TEST(History, EveryColumnsUnitIsTheOneItsNameCarries) {
  // The suffix of a name says its unit (config/README: a unit in every name).
  const std::map<std::string, std::string> suffix{{"_s", "s"},     {"_m", "m"},         {"_mps", "m/s"},
                                                  {"_deg", "deg"}, {"_degps", "deg/s"}, {"_kt", "kt"},
                                                  {"_kW", "kW"},   {"_kNm", "kN m"},    {"_radps", "rad/s"}};
  for (const auto& c : kHistoryColumns) {
    const std::string n = c.name;
    std::string unit = "-";
    for (const auto& [s, u] : suffix) {
      if (n.size() > s.size() && n.compare(n.size() - s.size(), s.size(), s) == 0) unit = u;
    }
    EXPECT_EQ(c.unit, unit) << n;
    EXPECT_GT(std::string(c.meaning).size(), 5u) << n;
    EXPECT_GE(c.decimals, 0) << n;
  }
}

TEST(History, ARowIsEachColumnsValueWithItsDecimals) {
  HistoryRow r{};
  r.s.t_s = 1.23456;
  r.s.roll_rad = 0.1;
  r.s.airspeed_mps = 30.0;
  r.s.total_power_W = 2'345'678.0;
  r.s.deck_cue = hsim::ship::LandingCue::kGreen;
  r.s.human_in_control = true;
  r.s.ios_seq = 4'000'000'000U;
  const std::string line = written(r);
  std::vector<std::string> f;
  std::size_t a = 0;
  for (std::size_t b; (b = line.find(',', a)) != std::string::npos; a = b + 1) f.push_back(line.substr(a, b - a));
  f.push_back(line.substr(a));
  ASSERT_EQ(f.size(), kHistoryColumns.size());
  const auto at = [&](const char* name) {
    for (std::size_t i = 0; i < kHistoryColumns.size(); ++i) {
      if (std::string(kHistoryColumns[i].name) == name) return f[i];
    }
    return std::string("?");
  };
  EXPECT_EQ(at("t_s"), "1.2346");
  EXPECT_EQ(at("roll_deg"), "5.730");
  EXPECT_EQ(at("airspeed_kt"), "58.32");  // 30 m/s
  EXPECT_EQ(at("power_kW"), "2345.7");
  EXPECT_EQ(at("deck_cue"), "2");
  EXPECT_EQ(at("human_in_control"), "1");
  EXPECT_EQ(at("ios_seq"), "4000000000");
  EXPECT_EQ(at("north_m"), "0.000");
}

}  // namespace
