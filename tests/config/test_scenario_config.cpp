#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "config/executive_config.hpp"
#include "config/scenario_config.hpp"
#include "config/toml_reader.hpp"

TEST(ScenarioConfig, TheFourMissionsLoad) {
  for (const char* n : {"port-quarter-12kt", "port-quarter-anchor", "stern-12kt", "stern-anchor"}) {
    const auto c = hsim::config::load_scenario(hsim::config::config_dir() + "/scenarios/" + n + ".toml");
    EXPECT_EQ(c.name, n);
    EXPECT_EQ(c.sea_state, 5);
    EXPECT_EQ(c.approach, std::string(n).rfind("stern", 0) == 0 ? "stern" : "port-quarter");
    EXPECT_DOUBLE_EQ(c.ship_speed_kt, std::string(n).find("12kt") != std::string::npos ? 12.0 : 0.0);
  }
  EXPECT_EQ(hsim::config::load_scenario(hsim::config::default_scenario_path()).name, "port-quarter-12kt");
}

TEST(ScenarioConfig, ErrorsNameFileLineAndKey) {
  const auto path = std::filesystem::temp_directory_path() / "hsim_bad_scenario.toml";
  std::ofstream(path) << "[scenario]\nname = \"x\"\n[mission]\napproach = \"starboard\"\n";
  try {
    hsim::config::load_scenario(path.string());
    FAIL() << "accepted a bad approach";
  } catch (const hsim::config::ConfigError& e) {
    EXPECT_EQ(std::string(e.what()),
              path.string() + ":4: mission.approach: must be one of stern, port-quarter (got \"starboard\")");
  }
  std::ofstream(path) << "[scenario]\nname = \"x\"\n[ship]\nspeed_knots = 12\n";
  EXPECT_THROW(hsim::config::load_scenario(path.string()), hsim::config::ConfigError);
  std::filesystem::remove(path);
}

TEST(ScenarioConfig, CommandLineOverridesAreValidatedLikeTheFile) {
  const std::string path = hsim::config::default_scenario_path();
  const auto c = hsim::config::load_scenario(
      path, {"ship.speed_kt=0", "mission.approach=stern", "scenario.seed=42", "wind.speed_kt=15.5"});
  EXPECT_DOUBLE_EQ(c.ship_speed_kt, 0.0);
  EXPECT_EQ(c.approach, "stern");
  EXPECT_EQ(c.seed, 42u);
  EXPECT_DOUBLE_EQ(c.wind_speed_kt, 15.5);
  try {
    hsim::config::load_scenario(path, {"ship.speed_kt=99"});
    FAIL();
  } catch (const hsim::config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("ship.speed_kt: must be in [0, 35] (got 99)"), std::string::npos) << e.what();
  }
  EXPECT_THROW(hsim::config::load_scenario(path, {"ship.speed_knots=3"}), hsim::config::ConfigError);
  EXPECT_THROW(hsim::config::load_scenario(path, {"noequals"}), hsim::config::ConfigError);
}

namespace {
TEST(ScenarioConfig, PlaceAndTimeOfDay) {
  // The four missions: Ligurian Sea off La Spezia, 2026-06-21T08:00:00Z.
  const auto c = hsim::config::load_scenario(hsim::config::default_scenario_path());
  EXPECT_DOUBLE_EQ(c.place_latitude_deg, 43.95);
  EXPECT_DOUBLE_EQ(c.place_longitude_deg, 9.80);
  EXPECT_DOUBLE_EQ(c.place_utc_s, 1782028800.0);  // date -u -d 2026-06-21T08:00:00Z +%s
  EXPECT_EQ(hsim::config::format_utc(c.place_utc_s), "2026-06-21T08:00:00Z");
  EXPECT_EQ(hsim::config::format_utc(1782028812.5), "2026-06-21T08:00:12.5Z");
  EXPECT_EQ(hsim::config::format_utc(hsim::config::kDefaultUtcS), "2000-01-01T12:00:00Z");
  EXPECT_EQ(hsim::config::format_utc(951782400.0), "2000-02-29T00:00:00Z");         // a leap day
  EXPECT_EQ(hsim::config::format_utc(1782028812.9999997), "2026-06-21T08:00:13Z");  // rounds to the microsecond
  EXPECT_EQ(hsim::config::format_utc(-0.5), "1969-12-31T23:59:59.5Z");
  // --set takes a TOML date-time like the file, offsets included.
  const auto o = hsim::config::load_scenario(hsim::config::default_scenario_path(),
                                             {"place.utc=2026-12-21T18:30:00+01:00", "place.latitude_deg=-33.9"});
  EXPECT_DOUBLE_EQ(o.place_utc_s, 1797874200.0);  // 2026-12-21T17:30:00Z
  EXPECT_DOUBLE_EQ(o.place_latitude_deg, -33.9);
  try {
    hsim::config::load_scenario(hsim::config::default_scenario_path(), {"place.utc=2026-06-21"});
    FAIL() << "accepted a date without a time";
  } catch (const hsim::config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("place.utc: must be a TOML date-time with a UTC offset"), std::string::npos)
        << e.what();
  }
}
}  // namespace
