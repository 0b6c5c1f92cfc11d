#pragma once
// From the rig file's [visual] section (config) to the visual link's
// configuration (hal): the same fields, checked once more by VisualLink.
#include <numbers>

#include "config/visual_config.hpp"
#include "hal/visual_geodesy.hpp"
#include "hal/visual_link.hpp"

namespace hsim::app {

// Throws std::runtime_error for an unknown protocol name (read_visual has
// already rejected those with file:line).
hal::VisualLinkConfig to_link_config(const config::VisualConfig& c);

inline hal::VisualOrigin to_origin(const config::VisualConfig& c) noexcept {
  constexpr double k = std::numbers::pi / 180.0;
  return {c.origin_latitude_deg * k, c.origin_longitude_deg * k, c.origin_altitude_m};
}

}  // namespace hsim::app
