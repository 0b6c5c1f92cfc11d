#include "config/scenario_inputs.hpp"

#include <algorithm>

#include "config/airwake_config.hpp"
#include "config/toml_reader.hpp"

namespace hsim::config {

std::vector<std::string> airwake_angle_files(const std::string& table_path) {
  Document doc(table_path);
  std::vector<std::string> files;
  for (const Section& a : doc.root().array_of_tables("angle", 1))
    files.push_back(relative_to_file(table_path, a.string("file")));
  return files;
}

std::string ship_rao_path(const std::string& ship_path) {
  Document doc(ship_path);
  const auto rao = doc.root().optional_section("rao");
  if (!rao || rao->string_or("source", "closed_form") != "file") return {};
  return relative_to_file(ship_path, rao->string("file"));
}

std::vector<std::string> scenario_input_files(const ScenarioConfig& s) {
  const std::string ship = s.resolve(s.ship_file);
  std::vector<std::string> files{s.path, s.resolve(s.aircraft_file), s.resolve(s.executive_file), ship,
                                 s.resolve(s.rig_file)};
  if (std::string rao = ship_rao_path(ship); !rao.empty()) files.push_back(std::move(rao));
  if (s.airwake.value_or(true)) {
    if (const std::string table = ship_airwake_path(ship); !table.empty()) {
      files.push_back(table);
      for (auto& f : airwake_angle_files(table)) files.push_back(std::move(f));
    }
  }
  std::vector<std::string> unique;
  for (auto& f : files)
    if (std::find(unique.begin(), unique.end(), f) == unique.end()) unique.push_back(std::move(f));
  return unique;
}

}  // namespace hsim::config
