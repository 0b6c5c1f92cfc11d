// The channel table of docs/architecture.md is tasks::kChannels, row for row
// (the one source; the code's table is beside DataPath).
#include <gtest/gtest.h>

#include <fstream>
#include <string>
#include <vector>

#include "tasks/data_path.hpp"

namespace {

std::string plain(std::string s) {
  std::string out;
  for (char c : s) {
    if (c != '`') out += c;
  }
  const auto b = out.find_first_not_of(' '), e = out.find_last_not_of(' ');
  return b == std::string::npos ? std::string() : out.substr(b, e - b + 1);
}

std::vector<std::vector<std::string>> doc_rows() {
  std::ifstream f(std::string(HSIM_SOURCE_DIR) + "/docs/architecture.md");
  std::vector<std::vector<std::string>> rows;
  bool in_table = false;
  for (std::string line; std::getline(f, line);) {
    if (line.rfind("| channel | payload | producer | consumers | rate |", 0) == 0) {
      in_table = true;
      continue;
    }
    if (!in_table || line.rfind("|---", 0) == 0) continue;
    if (line.rfind("|", 0) != 0) break;
    std::vector<std::string> cells;
    std::size_t a = 1;
    for (std::size_t b; (b = line.find(" | ", a)) != std::string::npos; a = b + 3)
      cells.push_back(plain(line.substr(a, b - a)));
    cells.push_back(plain(line.substr(a, line.rfind('|') - a)));
    rows.push_back(cells);
  }
  return rows;
}

TEST(DataPath, TheArchitectureDocsChannelTableIsTheCodes) {
  const auto rows = doc_rows();
  ASSERT_EQ(rows.size(), hsim::tasks::kChannels.size()) << "docs/architecture.md: one row per tasks::kChannels entry";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const hsim::tasks::ChannelInfo& c = hsim::tasks::kChannels[i];
    ASSERT_EQ(rows[i].size(), 5u) << "row " << i;
    EXPECT_EQ(rows[i][0], plain(c.name));
    EXPECT_EQ(rows[i][1], plain(c.payload)) << c.name;
    EXPECT_EQ(rows[i][2], plain(c.producer)) << c.name;
    EXPECT_EQ(rows[i][3], plain(c.consumers)) << c.name;
    EXPECT_EQ(rows[i][4], plain(c.rate)) << c.name;
  }
}

}  // namespace
