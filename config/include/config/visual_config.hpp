#pragma once
// The [visual] section of the rig file: where the visual frames go and in
// which protocols (config/rig/visual.md). Plain data; the composition root
// turns it into hal::VisualLinkConfig field by field (same names).
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "config/toml_reader.hpp"

namespace hsim::config {

inline constexpr std::string_view kDefaultFgShipModel = "Models/Maritime/Military/OliverPerryFFG.xml";

struct VisualDestinationConfig {
  std::string protocol;  // "hsim-visual", "flightgear-fdm", "flightgear-ship", "xplane"
  std::string host = "127.0.0.1";
  std::uint16_t port = 0;
  std::uint32_t every_frames = 1;  // one visual frame in N goes here
};

struct VisualConfig {
  bool enabled = true;
  std::uint32_t divisor = 6;  // visual period in base ticks (6 x 2.6 ms = 15.6 ms)
  // Where and when, for a site whose scenery or schedule fixes them: the
  // geodetic point of the world origin (mean sea surface under the NED
  // origin) and the UTC of sim time 0. Unset = the scenario's [place].
  std::optional<double> origin_latitude_deg;
  std::optional<double> origin_longitude_deg;
  double origin_altitude_m = 0.0;                     // height of the mean sea surface above the WGS-84 ellipsoid
  std::optional<double> utc_s;                        // seconds since 1970-01-01T00:00:00Z
  std::vector<VisualDestinationConfig> destinations;  // default: hsim-visual to 127.0.0.1:5600
  std::string fg_ship_callsign = "SHIP";
  // Relative to FG_ROOT. The default is a frigate with a flight deck that
  // Debian's FlightGear installs (package flightgear-data-models:
  // /usr/share/games/flightgear/Models/Maritime/Military/OliverPerryFFG.xml).
  std::string fg_ship_model = std::string(kDefaultFgShipModel);
  std::int32_t xplane_ship_index = 1;
  std::uint32_t xplane_override_period_frames = 64;
  std::int32_t send_buffer_bytes = 0;
  std::uint32_t scene_period_frames = 16;  // hsim-visual: the scene datagram with one frame in N
};

inline constexpr std::uint16_t kDefaultHsimVisualPort = 5600;

// What a rig file without [visual] gives: hsim-visual to 127.0.0.1:5600.
VisualConfig default_visual();

// Reads a [visual] table. Throws ConfigError (file:line: key: what).
VisualConfig read_visual(const Section& visual);

// "protocol:host:port" or "protocol:host" (the protocol's default port), as
// `hsim run --visual-to` and `hsim visual-check --to` take it. Throws
// std::invalid_argument naming what is wrong.
VisualDestinationConfig parse_visual_destination(const std::string& spec);

}  // namespace hsim::config
