#pragma once
// Loads everything a simulation run needs from a scenario file and its
// command-line overrides: the aircraft (with its landing gear), the ship, the
// sea, the executive settings. Errors are ConfigError (file:line: key: why).
// The visual output comes from the rig file (apply_visual, visual_setup.hpp).
#include <string>
#include <vector>

#include "config/executive_config.hpp"
#include "tasks/simulation.hpp"

namespace hsim::app {

struct LoadedSetup {
  tasks::SimSetup sim;
  config::ExecutiveConfig executive;
};

LoadedSetup load_setup(const std::string& scenario_path, const std::vector<std::string>& overrides);

}  // namespace hsim::app
