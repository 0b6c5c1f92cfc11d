#pragma once
// config/scenarios/*.toml: one deck-landing mission. A scenario names its
// aircraft, ship, rig and executive files (relative to the config directory
// unless absolute); anything can be overridden on the command line.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace hsim::config {

inline constexpr double kDefaultUtcS = 946728000.0;  // 2000-01-01T12:00:00Z

struct ScenarioConfig {
  std::string path;  // the scenario file itself
  std::string name;
  std::string description;
  std::string aircraft_file = "aircraft/aw101.toml";
  std::string ship_file = "ship/frigate.toml";
  std::string rig_file = "rig/default.toml";
  std::string executive_file = "executive.toml";
  // Fly the aircraft file's [control_system] (actuators, delays) if it has
  // one; false: the blades get the rigging's angles directly (as a file
  // without the section).
  bool control_system = true;

  // Sea.
  int sea_state = 5;  // Bales (1983) North Atlantic table; 0 = use hs_m / tp_s
  double hs_m = 0.0;
  double tp_s = 0.0;
  double wave_from_rel_bow_deg = 30.0;  // mean wave direction relative to the bow (0 = head sea)
  double spreading_s = 2.0;             // cos^(2s) exponent
  std::uint64_t seed = 1;

  // Ship.
  double ship_speed_kt = 12.0;
  double ship_heading_deg = 0.0;

  // Wind (steady, world): true wind; wind over deck = true wind - ship velocity.
  double wind_speed_kt = 0.0;
  double wind_from_deg = 0.0;
  // The ship's airwake ([wind] airwake): the wake of its hangar felt by every
  // part of the aircraft (models/airwake). Unset: on when the ship file names
  // an airwake table. True with a ship that names none is an error.
  std::optional<bool> airwake;

  // Place and time, for the visual systems (the physics is flat-world and
  // timeless): the geodetic point of the world origin (mean sea surface under
  // the NED origin) and the UTC of sim time 0. Directions above (ship heading,
  // wind) are true. Default: 0 N 0 E at 2000-01-01T12:00:00Z (sun high).
  double place_latitude_deg = 0.0;
  double place_longitude_deg = 0.0;
  double place_utc_s = kDefaultUtcS;  // seconds since 1970-01-01T00:00:00Z

  // Mission.
  std::string approach = "port-quarter";  // "stern" | "port-quarter"
  // Initial aircraft position relative to the landing spot, ship axes (x to
  // the bow, y to starboard), metres, and height of the wheels above the deck.
  double start_x_m = -250.0;
  double start_y_m = -150.0;
  double start_height_m = 40.0;
  double start_speed_kt = 30.0;  // ground speed relative to the ship along the approach
  double duration_s = 300.0;     // time-out
  double on_deck_hold_s = 30.0;  // after touchdown, to check it stays on the deck
  bool autopilot = true;         // the automatic pilot flies; false = the inceptors do

  std::string resolve(const std::string& file) const;  // relative to the config dir
};

// `overrides` are "section.key=value" assignments applied before validation,
// so an override is checked exactly like the file's own value.
ScenarioConfig load_scenario(const std::string& path, const std::vector<std::string>& overrides = {});
std::string default_scenario_path();

// "2026-06-21T08:00:00Z" (whole seconds; ".5" and so on when there is a fraction).
std::string format_utc(double utc_s);

}  // namespace hsim::config
