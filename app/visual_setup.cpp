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
    hd.every_frames = d.every_frames;
    l.destinations.push_back(hd);
  }
  l.fg_ship_callsign = c.fg_ship_callsign;
  l.fg_ship_model = c.fg_ship_model;
  l.xplane_ship_index = c.xplane_ship_index;
  l.xplane_override_period_frames = c.xplane_override_period_frames;
  l.send_buffer_bytes = c.send_buffer_bytes;
  l.scene_period_frames = c.scene_period_frames;
  return l;
}

std::vector<config::VisualDestinationConfig> parse_destinations(const std::vector<std::string>& specs,
                                                                const char* option) {
  std::vector<config::VisualDestinationConfig> out;
  for (const std::string& spec : specs) {
    try {
      out.push_back(config::parse_visual_destination(spec));
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(std::string(option) + " " + spec + ": " + e.what());
    }
  }
  return out;
}

void apply_visual(const config::VisualConfig& c, const std::vector<std::string>& visual_to, tasks::SimSetup& s) {
  config::VisualConfig v = c;
  if (!visual_to.empty()) {
    v.destinations = parse_destinations(visual_to, "--visual-to");
  } else if (!v.enabled) {
    v.destinations.clear();
  }
  s.visual_link = to_link_config(v);
  s.visual_origin = to_origin(v, s.scenario);
  s.visual_divisor = v.divisor;
}

}  // namespace hsim::app
