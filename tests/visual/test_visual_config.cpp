#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "config/rig_config.hpp"
#include "config/toml_reader.hpp"
#include "config/visual_config.hpp"

namespace {

using hsim::config::ConfigError;
using hsim::config::Document;
using hsim::config::read_visual;

TEST(VisualConfig, DefaultsToHsimVisualOnLoopback) {
  const Document doc = Document::from_string("[visual]\n", "rig.toml");
  const auto c = read_visual(doc.root().section("visual"));
  doc.finish();
  ASSERT_EQ(c.destinations.size(), 1u);
  EXPECT_EQ(c.destinations[0].protocol, "hsim-visual");
  EXPECT_EQ(c.destinations[0].host, "127.0.0.1");
  EXPECT_EQ(c.destinations[0].port, 5600);
  EXPECT_EQ(c.divisor, 6u);
}

TEST(VisualConfig, ReadsTheDocumentedExample) {
  // The ```toml example of config/rig/visual.md, read from the document itself.
  std::ifstream md(std::string(HSIM_SOURCE_DIR) + "/config/rig/visual.md");
  ASSERT_TRUE(md.good());
  std::stringstream all;
  all << md.rdbuf();
  const std::string doc_text = all.str();
  const auto begin = doc_text.find("```toml\n");
  ASSERT_NE(begin, std::string::npos);
  const auto end = doc_text.find("```", begin + 8);
  ASSERT_NE(end, std::string::npos);
  const std::string text = doc_text.substr(begin + 8, end - begin - 8);
  const Document doc = Document::from_string(text, "rig.toml");
  const auto c = read_visual(doc.root().section("visual"));
  doc.finish();
  ASSERT_EQ(c.destinations.size(), 4u);
  EXPECT_EQ(c.destinations[1].protocol, "flightgear-fdm");
  EXPECT_EQ(c.destinations[1].port, 5500);
  EXPECT_EQ(c.destinations[3].port, 49000);  // X-Plane's receive port by default
  EXPECT_EQ(c.destinations[3].host, "192.168.1.20");
  EXPECT_DOUBLE_EQ(c.origin_latitude_deg.value_or(0.0), 50.08);
  EXPECT_DOUBLE_EQ(c.utc_s.value_or(0.0), 1773988200.0);  // 2026-03-20T06:30:00Z
  EXPECT_EQ(c.fg_ship_callsign, "FREMM");
  EXPECT_EQ(c.xplane_ship_index, 1);
}

std::string error_of(const std::string& text) {
  try {
    const Document doc = Document::from_string(text, "rig.toml");
    read_visual(doc.root().section("visual"));
    doc.finish();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(VisualConfig, ErrorsNameTheFileLineAndKey) {
  EXPECT_EQ(error_of("[visual]\n[[visual.destination]]\nprotocol = \"fgfs\"\n")
                .rfind("rig.toml:3: visual.destination[0].protocol", 0),
            0u)
      << error_of("[visual]\n[[visual.destination]]\nprotocol = \"fgfs\"\n");
  EXPECT_NE(
      error_of("[visual]\n[[visual.destination]]\nprotocol = \"xplane\"\nhost = \"xp.local\"\n").find("numeric IPv4"),
      std::string::npos);
  EXPECT_NE(
      error_of(
          "[visual]\n[[visual.destination]]\nprotocol = \"flightgear-ship\"\n[visual.flightgear]\nship_model = \"\"\n")
          .find("rig.toml:5: visual.flightgear.ship_model"),
      std::string::npos);
  EXPECT_NE(error_of("[visual]\nport = 5600\n").find("visual.port"), std::string::npos);  // unknown key
  EXPECT_NE(error_of("[visual]\n[visual.flightgear]\nship_callsign = \"TOOLONGCS\"\n").find("1..7"), std::string::npos);
}

TEST(VisualConfig, PlaceAndTimeComeFromTheScenarioUnlessTheRigGivesThem) {
  const Document none = Document::from_string("[visual]\n", "rig.toml");
  const auto c = read_visual(none.root().section("visual"));
  EXPECT_FALSE(c.origin_latitude_deg.has_value());
  EXPECT_FALSE(c.origin_longitude_deg.has_value());
  EXPECT_FALSE(c.utc_s.has_value());
  // Offsets other than Z are UTC plus the offset.
  const Document site = Document::from_string(
      "[visual]\norigin_latitude_deg = 43.1\norigin_longitude_deg = 5.9\nutc = 2026-06-21T10:00:00+02:00\n",
      "rig.toml");
  const auto s = read_visual(site.root().section("visual"));
  site.finish();
  EXPECT_DOUBLE_EQ(*s.origin_latitude_deg, 43.1);
  EXPECT_DOUBLE_EQ(*s.utc_s, 1782028800.0);  // 2026-06-21T08:00:00Z
  // Half an origin, a time of day without a date or offset: file:line: key: reason.
  EXPECT_NE(
      error_of("[visual]\norigin_latitude_deg = 43.1\n")
          .find("rig.toml:2: visual.origin_latitude_deg: give origin_latitude_deg and origin_longitude_deg together"),
      std::string::npos)
      << error_of("[visual]\norigin_latitude_deg = 43.1\n");
  EXPECT_NE(error_of("[visual]\nutc = 2026-06-21T08:00:00\n")
                .find("rig.toml:2: visual.utc: must be a TOML date-time with a UTC offset"),
            std::string::npos)
      << error_of("[visual]\nutc = 2026-06-21T08:00:00\n");
  EXPECT_NE(error_of("[visual]\nutc = \"08:00\"\n").find("(got a string)"), std::string::npos);
}

TEST(VisualConfig, TheShipGoesToFlightGearWithAnInstalledModelByDefault) {
  // Debian's flightgear-data-models installs this frigate (with a flight deck) under FG_ROOT.
  const Document doc =
      Document::from_string("[visual]\n[[visual.destination]]\nprotocol = \"flightgear-ship\"\n", "rig.toml");
  const auto c = read_visual(doc.root().section("visual"));
  doc.finish();
  EXPECT_EQ(c.fg_ship_model, "Models/Maritime/Military/OliverPerryFFG.xml");
  EXPECT_EQ(c.destinations.at(0).port, 5000);
}

TEST(VisualConfig, TheRigFileCarriesItsVisualSection) {
  const auto with = hsim::config::load_rig_file_from_string("[visual]\ndivisor = 12\n", "rig.toml");
  ASSERT_TRUE(with.visual.has_value());
  EXPECT_EQ(with.visual->divisor, 12u);
  EXPECT_FALSE(hsim::config::load_rig_file_from_string("", "rig.toml").visual.has_value());
}

TEST(VisualConfig, DestinationSpecsOfTheCommandLine) {
  using hsim::config::parse_visual_destination;
  const auto a = parse_visual_destination("flightgear-fdm:10.0.0.2:5511");
  EXPECT_EQ(a.protocol, "flightgear-fdm");
  EXPECT_EQ(a.host, "10.0.0.2");
  EXPECT_EQ(a.port, 5511);
  EXPECT_EQ(parse_visual_destination("xplane:127.0.0.1").port, 49000) << "the protocol's default port";
  EXPECT_EQ(parse_visual_destination("flightgear-ship:127.0.0.1").port, 5000);
  const auto message = [](const std::string& spec) {
    try {
      parse_visual_destination(spec);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message("fgfs:127.0.0.1:5500").find("unknown protocol"), std::string::npos);
  EXPECT_NE(message("xplane:xp.local").find("numeric IPv4"), std::string::npos);
  EXPECT_NE(message("xplane:127.0.0.1:0").find("1..65535"), std::string::npos);
  EXPECT_NE(message("xplane:127.0.0.1:49000x").find("1..65535"), std::string::npos);
  EXPECT_NE(message("hsim-visual").find("protocol:host"), std::string::npos);
}

}  // namespace
