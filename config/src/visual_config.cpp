#include "config/visual_config.hpp"

#include <arpa/inet.h>

#include <charconv>
#include <stdexcept>

namespace hsim::config {

namespace {
const std::vector<std::string> kProtocols = {"hsim-visual", "flightgear-fdm", "flightgear-ship", "xplane"};
std::uint16_t default_port(const std::string& protocol) {
  if (protocol == "flightgear-fdm") return 5500;
  if (protocol == "flightgear-ship") return 5000;
  if (protocol == "xplane") return 49000;
  return kDefaultHsimVisualPort;
}
}  // namespace

VisualConfig read_visual(const Section& v) {
  VisualConfig c;
  c.enabled = v.boolean_or("enabled", true);
  c.divisor = static_cast<std::uint32_t>(v.integer_or("divisor", c.divisor, 1, 1000));
  if (v.has("origin_latitude_deg") != v.has("origin_longitude_deg")) {
    const char* given = v.has("origin_latitude_deg") ? "origin_latitude_deg" : "origin_longitude_deg";
    v.fail(given, "give origin_latitude_deg and origin_longitude_deg together (or neither: the scenario's [place])");
  }
  if (v.has("origin_latitude_deg")) {
    c.origin_latitude_deg = v.number("origin_latitude_deg", Range::closed(-89.0, 89.0));
    c.origin_longitude_deg = v.number("origin_longitude_deg", Range::closed(-180.0, 180.0));
  }
  c.origin_altitude_m = v.number_or("origin_altitude_m", 0.0, Range::closed(-500.0, 9000.0));
  if (v.has("utc")) c.utc_s = v.utc_or("utc", 0.0);
  for (const Section& d : v.array_of_tables("destination", 0)) {
    VisualDestinationConfig dc;
    dc.protocol = d.choice("protocol", kProtocols, "");
    if (dc.protocol.empty())
      d.fail("protocol", "is required (one of hsim-visual, flightgear-fdm, flightgear-ship, xplane)");
    dc.host = d.string_or("host", "127.0.0.1");
    in_addr a{};
    if (inet_pton(AF_INET, dc.host.c_str(), &a) != 1)
      d.fail("host", "must be a numeric IPv4 address (got \"" + dc.host + "\")");
    dc.port = static_cast<std::uint16_t>(d.integer_or("port", default_port(dc.protocol), 1, 65535));
    dc.every_frames = static_cast<std::uint32_t>(d.integer_or("every_frames", 1, 1, 1000));
    c.destinations.push_back(dc);
  }
  if (c.destinations.empty()) c.destinations = default_visual().destinations;
  bool fg_ship = false;
  for (const auto& d : c.destinations) fg_ship |= d.protocol == "flightgear-ship";
  if (auto fg = v.optional_section("flightgear")) {
    c.fg_ship_callsign = fg->string_or("ship_callsign", c.fg_ship_callsign);
    if (c.fg_ship_callsign.empty() || c.fg_ship_callsign.size() > 7)
      fg->fail("ship_callsign", "must be 1..7 characters");
    c.fg_ship_model = fg->string_or("ship_model", c.fg_ship_model);
    if (c.fg_ship_model.size() > 95) fg->fail("ship_model", "must be at most 95 characters");
    if (fg_ship && c.fg_ship_model.empty()) fg->fail("ship_model", "must name a model (a path relative to FG_ROOT)");
  }
  if (auto xp = v.optional_section("xplane")) {
    c.xplane_ship_index = static_cast<std::int32_t>(xp->integer_or("ship_index", c.xplane_ship_index, -1, 19));
    c.xplane_override_period_frames = static_cast<std::uint32_t>(
        xp->integer_or("override_period_frames", c.xplane_override_period_frames, 1, 100000));
  }
  c.send_buffer_bytes = static_cast<std::int32_t>(v.integer_or("send_buffer_bytes", 0, 0, 16 * 1024 * 1024));
  c.scene_period_frames =
      static_cast<std::uint32_t>(v.integer_or("scene_period_frames", c.scene_period_frames, 1, 100000));
  return c;
}

VisualConfig default_visual() {
  VisualConfig c;
  c.destinations.push_back({"hsim-visual", "127.0.0.1", kDefaultHsimVisualPort});
  return c;
}

VisualDestinationConfig parse_visual_destination(const std::string& spec) {
  const auto a = spec.find(':');
  if (a == std::string::npos || a == 0)
    throw std::invalid_argument("must be protocol:host[:port] (got \"" + spec + "\")");
  VisualDestinationConfig d;
  d.protocol = spec.substr(0, a);
  bool known = false;
  for (const auto& p : kProtocols) known |= d.protocol == p;
  if (!known) {
    throw std::invalid_argument("unknown protocol \"" + d.protocol +
                                "\" (one of hsim-visual, flightgear-fdm, flightgear-ship, xplane)");
  }
  const auto b = spec.find(':', a + 1);
  d.host = spec.substr(a + 1, b == std::string::npos ? std::string::npos : b - a - 1);
  in_addr addr{};
  if (inet_pton(AF_INET, d.host.c_str(), &addr) != 1) {
    throw std::invalid_argument("host must be a numeric IPv4 address (got \"" + d.host + "\")");
  }
  d.port = default_port(d.protocol);
  if (b != std::string::npos) {
    const std::string p = spec.substr(b + 1);
    int port = 0;
    const auto r = std::from_chars(p.data(), p.data() + p.size(), port);
    if (r.ec != std::errc() || r.ptr != p.data() + p.size() || port < 1 || port > 65535) {
      throw std::invalid_argument("port must be 1..65535 (got \"" + p + "\")");
    }
    d.port = static_cast<std::uint16_t>(port);
  }
  return d;
}

}  // namespace hsim::config
