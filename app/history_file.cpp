#include "history_file.hpp"

#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

namespace hsim::app {

HistoryFile HistoryFile::read(const std::string& path) {
  HistoryFile t;
  std::ifstream f(path);
  std::string line;
  if (!std::getline(f, line)) return t;
  std::stringstream hs(line);
  for (std::string n; std::getline(hs, n, ',');) t.names_.push_back(n);
  t.cols_.resize(t.names_.size());
  while (std::getline(f, line)) {
    std::stringstream ls(line);
    std::size_t i = 0;
    for (std::string v; std::getline(ls, v, ',') && i < t.cols_.size(); ++i) {
      t.cols_[i].push_back(std::strtod(v.c_str(), nullptr));
    }
  }
  return t;
}

bool HistoryFile::has(tasks::HistoryName n) const noexcept {
  for (const std::string& s : names_) {
    if (s == n.name) return true;
  }
  return false;
}

const std::vector<double>& HistoryFile::col(tasks::HistoryName n) const noexcept {
  static const std::vector<double> none;
  for (std::size_t i = 0; i < names_.size(); ++i) {
    if (names_[i] == n.name) return cols_[i];
  }
  return none;
}

nlohmann::json history_columns_json() {
  nlohmann::json cols = nlohmann::json::array();
  for (const tasks::HistoryColumn& c : tasks::kHistoryColumns) {
    cols.push_back({{"name", c.name}, {"unit", c.unit}, {"decimals", c.decimals}, {"meaning", c.meaning}});
  }
  return {{"file", "history.csv"}, {"columns", cols}};
}

}  // namespace hsim::app
