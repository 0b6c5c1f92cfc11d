#pragma once
// From the rig file's [visual] section (config) to the visual link's
// configuration (hal): the same fields, checked once more by VisualLink.
#include <string>
#include <vector>

#include "common/units.hpp"
#include "config/scenario_config.hpp"
#include "config/visual_config.hpp"
#include "hal/visual/visual_geodesy.hpp"
#include "hal/visual/visual_link.hpp"
#include "tasks/sim_setup.hpp"

namespace hsim::app {

// Throws std::runtime_error for an unknown protocol name (read_visual has
// already rejected those with file:line).
hal::VisualLinkConfig to_link_config(const config::VisualConfig& c);

// Where and when the world is: the rig's [visual] origin and utc where it
// gives them (a site whose scenery covers one place), else the scenario's
// [place] (config/scenarios/README.md).
inline hal::VisualOrigin to_origin(const config::VisualConfig& c, const config::ScenarioConfig& sc) noexcept {
  return {units::deg_to_rad(c.origin_latitude_deg.value_or(sc.place_latitude_deg)),
          units::deg_to_rad(c.origin_longitude_deg.value_or(sc.place_longitude_deg)), c.origin_altitude_m,
          c.utc_s.value_or(sc.place_utc_s)};
}

// The visual output of a run: `c` (the rig file's [visual] section, or the
// defaults: hsim-visual to 127.0.0.1:5600) with its destinations replaced by
// `visual_to` when that is not empty ("protocol:host[:port]" each, as
// --visual-to gives them); nothing is sent when [visual] enabled = false and
// no --visual-to asks for it. Throws std::runtime_error naming a bad spec.
void apply_visual(const config::VisualConfig& c, const std::vector<std::string>& visual_to, tasks::SimSetup& s);

// Destinations from "protocol:host[:port]" specs; `option` names the flag in errors.
std::vector<config::VisualDestinationConfig> parse_destinations(const std::vector<std::string>& specs,
                                                                const char* option);

}  // namespace hsim::app
