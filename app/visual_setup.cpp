#include <stdexcept>

#include "visual_setup.hpp"

namespace hsim::app {

hal::VisualLinkConfig to_link_config(const config::VisualConfig& c) {
  hal::VisualLinkConfig l;
  for (const auto& d : c.destinations) {
    hal::VisualDestination hd;
    if (!hal::parse_visual_protocol(d.protocol, hd.protocol))
      throw std::runtime_error("visual: unknown protocol " + d.protocol);
    hd.host = d.host;
    hd.port = d.port;
    l.destinations.push_back(hd);
  }
  l.fg_ship_callsign = c.fg_ship_callsign;
  l.fg_ship_model = c.fg_ship_model;
  l.xplane_ship_index = c.xplane_ship_index;
  l.xplane_override_period_frames = c.xplane_override_period_frames;
  l.send_buffer_bytes = c.send_buffer_bytes;
  return l;
}

}  // namespace hsim::app
