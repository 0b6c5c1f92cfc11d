#include "tasks/history.hpp"

#include <string>

namespace hsim::tasks {

const char* HistoryRow::csv_header() {
  static const std::string header = [] {
    std::string h;
    for (const HistoryColumn& c : kHistoryColumns) {
      if (!h.empty()) h += ',';
      h += c.name;
    }
    return h;
  }();
  return header.c_str();
}

void HistoryRow::write_csv(std::FILE* f) const {
  for (std::size_t i = 0; i < kHistoryColumnCount; ++i) {
    if (i != 0) std::fputc(',', f);
    std::fprintf(f, "%.*f", kHistoryColumns[i].decimals, kHistoryColumns[i].value(s));
  }
}

}  // namespace hsim::tasks
