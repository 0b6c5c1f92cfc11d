#pragma once
// A run's history.csv read back by column (the names of tasks/history.hpp,
// checked where they are written), for the report's plots and hsim airwake.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tasks/history.hpp"

namespace hsim::app {

class HistoryFile {
 public:
  // The file's columns as its header names them; no rows if it cannot be read.
  static HistoryFile read(const std::string& path);

  bool empty() const noexcept { return names_.empty(); }
  std::size_t rows() const noexcept { return cols_.empty() ? 0 : cols_.front().size(); }
  bool has(tasks::HistoryName n) const noexcept;
  // The column's values (empty when the file does not have it: an older run).
  const std::vector<double>& col(tasks::HistoryName n) const noexcept;

 private:
  std::vector<std::string> names_;
  std::vector<std::vector<double>> cols_;
};

// The columns of history.csv as a table for tools and the debrief page:
// name, unit, decimals and meaning, in file order (history-columns.json).
nlohmann::json history_columns_json();

}  // namespace hsim::app
