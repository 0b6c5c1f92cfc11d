// A run's report as units: history.csv read back by its column names, the
// columns' own description (history-columns.json), and the debrief page
// from a summary and an event log.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "debrief.hpp"
#include "history_file.hpp"

namespace hsim::app {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const char* name) {
  const fs::path d = fs::temp_directory_path() / (std::string(name) + "-" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

TEST(Reports, HistoryIsReadBackByColumnName) {
  const fs::path d = scratch("hsim-history");
  {
    std::ofstream f(d / "history.csv");
    f << tasks::HistoryRow::csv_header() << "\n";
    for (int i = 0; i < 3; ++i) {
      tasks::HistoryRow r{};
      r.s.t_s = 0.0156 * (i + 1);
      r.s.rel_pos_m = {-100.0 + i, 2.0, -10.0};
      r.s.wheel_height_over_deck_m = 9.0 - i;
      std::FILE* out = std::fopen((d / "tmp.csv").c_str(), "w");
      r.write_csv(out);
      std::fclose(out);
      std::ifstream in(d / "tmp.csv");
      std::string line;
      std::getline(in, line);
      f << line << "\n";
    }
  }
  const HistoryFile h = HistoryFile::read((d / "history.csv").string());
  ASSERT_EQ(h.rows(), 3u);
  EXPECT_TRUE(h.has("rel_x_m"));
  EXPECT_EQ(h.col("rel_x_m"), (std::vector<double>{-100.0, -99.0, -98.0}));
  EXPECT_EQ(h.col("wheel_height_m")[2], 7.0);
  EXPECT_EQ(h.col("t_s")[0], 0.0156);
  EXPECT_TRUE(HistoryFile::read((d / "absent.csv").string()).empty());
  fs::remove_all(d);
}

TEST(Reports, TheColumnsDescriptionIsTheTable) {
  const nlohmann::json j = history_columns_json();
  ASSERT_EQ(j["columns"].size(), tasks::kHistoryColumnCount);
  EXPECT_EQ(
      j["columns"][0],
      (nlohmann::json{
          {"name", "t_s"}, {"unit", "s"}, {"decimals", 4}, {"meaning", "simulated time at the end of the step"}}));
  EXPECT_EQ(j["file"], "history.csv");
}

TEST(Reports, TheDebriefPageShowsTheResultTheCommandsTheEventsAndTheColumns) {
  const fs::path d = scratch("hsim-debrief");
  std::ofstream(d / "history.csv") << tasks::HistoryRow::csv_header() << "\n";
  std::ofstream(d / "events.jsonl") << R"({"t_s":1.5,"source":"ios","event":"command","command":"freeze"})"
                                    << "\n"
                                    << "not json\n";
  const nlohmann::json summary = {
      {"scenario", "port-quarter-12kt <test>"},
      {"mission", {{"result", "landed"}, {"time_s", 61.25}, {"touchdown", {{"sink_mps", 0.8}}}}},
      {"ios",
       {{"address", "127.0.0.1:8080"},
        {"frozen_s", 4.0},
        {"commands", {{{"seq", 1}, {"t_s", 1.5}, {"command", "freeze"}}}}}}};
  write_debrief_page(d.string(), summary);
  std::ifstream f(d / "index.html");
  const std::string h{std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
  EXPECT_NE(h.find("port-quarter-12kt &lt;test&gt;"), std::string::npos) << "escaped";
  EXPECT_NE(h.find("<b>landed</b>"), std::string::npos);
  EXPECT_NE(h.find("sink_mps"), std::string::npos);
  EXPECT_NE(h.find("Instructor's commands"), std::string::npos);
  EXPECT_NE(h.find("2 lines of events.jsonl"), std::string::npos);
  EXPECT_NE(h.find("unreadable line"), std::string::npos);
  EXPECT_NE(h.find("The columns of history.csv"), std::string::npos);
  EXPECT_NE(h.find("<td>wheel_height_m</td>"), std::string::npos);
  fs::remove_all(d);
}

}  // namespace
}  // namespace hsim::app
