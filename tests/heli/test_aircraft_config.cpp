#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <sstream>

#include "config/control_system_config.hpp"
#include "heli_test_support.hpp"

namespace hsim::heli {
namespace {

std::string read(const std::string& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// A scratch file of this test's own: ctest runs every test case as its own
// process, in parallel, so a shared name would let two of them overwrite
// each other's file between writing and reading it.
std::string temp_path(const std::string& name) {
  const ::testing::TestInfo* t = ::testing::UnitTest::GetInstance()->current_test_info();
  return ::testing::TempDir() + "/" + (t ? std::string(t->test_suite_name()) + "." + t->name() + "." : "") + name;
}

// Writes a modified copy of the AW101 file and loads it; returns the error text.
std::string load_modified(const std::string& from, const std::string& to, const std::string& extra = "") {
  std::string text = read(test::aircraft_path("aw101.toml"));
  if (!from.empty()) {
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
  }
  text += extra;
  const std::string path = temp_path("aircraft_test.toml");
  std::ofstream(path) << text;
  try {
    (void)config::load_aircraft(path);
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(AircraftConfig, DefaultFilesLoadAndValidate) {
  const Params a = test::aw101();
  EXPECT_EQ(a.main_rotor.blade_count, 5);
  EXPECT_DOUBLE_EQ(a.main_rotor.omega_nominal_radps, 21.98);
  EXPECT_NEAR(2.0 * a.main_rotor.radius_m, 18.59, 1e-9);
  EXPECT_EQ(a.main_rotor.rotation, -1);
  EXPECT_EQ(a.engines.count, 3);
  ASSERT_EQ(a.landing_gear.size(), 3u);
  EXPECT_EQ(a.landing_gear[0].name, "nose");
  EXPECT_GT(a.landing_gear[0].position_body_m.x(), 0.0);
  const Params u = test::uh60a();
  EXPECT_EQ(u.main_rotor.blade_count, 4);
  EXPECT_NEAR(u.main_rotor.hinge_offset_m / u.main_rotor.radius_m, 0.0466, 1e-3);  // TM-85890
  EXPECT_NEAR(u.main_rotor.blade_count * u.main_rotor.chord_m / (3.14159265 * u.main_rotor.radius_m), 0.0821, 5e-4);
  // Lock number with GenHel's slope 5.73: 8.19 (TM-85890), within 1 %.
  const double gamma =
      1.225 * 5.73 * u.main_rotor.chord_m * std::pow(u.main_rotor.radius_m, 4) / u.main_rotor.blade_flap_inertia_kgm2;
  EXPECT_NEAR(gamma, 8.19, 0.08);
}

TEST(AircraftConfig, ErrorsNameFileLineAndKey) {
  const std::string e1 = load_modified("radius_m = 9.295", "radius_m = -9.295");
  EXPECT_TRUE(std::regex_search(e1, std::regex(R"(aircraft_test\.toml:\d+: main_rotor\.radius_m: must be > 0)"))) << e1;
  const std::string e2 = load_modified("", "", "\n[engines2]\nfoo = 1\n");
  EXPECT_NE(e2.find("engines2"), std::string::npos) << e2;
  EXPECT_NE(e2.find("unknown key"), std::string::npos) << e2;
  const std::string e3 =
      load_modified("tip_loss_factor = 0.97         # Wheatley", "tip_loss_fcator = 0.97         # Wheatley");
  EXPECT_NE(e3.find("main_rotor.tip_loss_fcator: unknown key"), std::string::npos) << e3;
}

TEST(AircraftConfig, PhysicallyInconsistentValuesAreRefusedWithTheReason) {
  const std::string cutout = load_modified("root_cutout_m = 1.86", "root_cutout_m = 9.5");
  EXPECT_NE(cutout.find("main_rotor.root_cutout_m: root cutout must lie between the hinge and the tip"),
            std::string::npos)
      << cutout;
  EXPECT_TRUE(std::regex_search(cutout, std::regex(R"(:\d+: main_rotor\.root_cutout_m)"))) << cutout;
  const std::string inertia = load_modified("ixx_kgm2 = 19900.0", "ixx_kgm2 = 0.0");
  EXPECT_NE(inertia.find("fuselage.ixx_kgm2"), std::string::npos) << inertia;
  const std::string ixz = load_modified("ixz_kgm2 = 5900.0", "ixz_kgm2 = 90000.0");
  EXPECT_NE(ixz.find("positive definite"), std::string::npos) << ixz;
  const std::string blade = load_modified("blade_mass_kg = 160.0", "blade_mass_kg = 4000.0");
  EXPECT_NE(blade.find("main_rotor.blade_mass_kg"), std::string::npos) << blade;
  const std::string rig = load_modified("long_cyclic_fwd_deg = -12.0", "long_cyclic_fwd_deg = 12.0");
  EXPECT_NE(rig.find("rigging.long_cyclic_fwd_deg: forward cyclic must lower theta1s"), std::string::npos) << rig;
  const std::string gear = load_modified("position_body_m = [5.57, 0.0, 1.90]", "position_body_m = [5.57, 0.0, -1.90]");
  EXPECT_NE(gear.find("landing_gear[0].position_body_m"), std::string::npos) << gear;
}

TEST(AircraftConfig, LandingGearTablesMayCarryContactModelKeys) {
  // Stiffness, friction etc. belong to the contact model's reader; the
  // aircraft reader reads name and position only and must not reject them.
  const std::string ok =
      load_modified("name = \"nose\"", "name = \"nose\"\nstiffness_Npm = 4.0e5\nfriction_coefficient = 0.6");
  EXPECT_EQ(ok, "");
}

// The modified AW101 file's control system at step dt_s; the error text.
std::string control_system_error(const std::string& from, const std::string& to, double dt_s = 0.0026,
                                 control_system::ControlSystemParams* out = nullptr) {
  std::string text = read(test::aircraft_path("aw101.toml"));
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  const std::string path = temp_path("aircraft_cs_test.toml");
  std::ofstream(path) << text;
  try {
    config::Document doc(path);
    const Params p = config::read_aircraft(doc);
    const auto spec = config::read_control_system(doc, p.rigging);
    EXPECT_TRUE(spec.has_value());
    if (spec) {
      const control_system::ControlSystemParams cs = spec->at_step(dt_s);
      if (out != nullptr) *out = cs;
    }
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "";
}

bool names_line_and_key(const std::string& e, const std::string& key) {
  return std::regex_search(e, std::regex("aircraft_cs_test\\.toml:[1-9][0-9]*: " +
                                         std::regex_replace(key, std::regex(R"([.\[\]])"), R"(\$&)") + ": "));
}

TEST(AircraftConfig, TheControlSystemIsReadWithItsUnitsAndItsDelaysInWholeTicks) {
  control_system::ControlSystemParams cs;
  ASSERT_EQ(control_system_error("actuator_delay_s = 0.0", "actuator_delay_s = 0.0208", 0.0026, &cs), "");
  EXPECT_EQ(cs.actuator_delay_ticks, 8u);
  EXPECT_EQ(cs.inceptor_delay_ticks, 0u);
  EXPECT_NEAR(cs.swashplate.pitch_per_m_radpm, 229.18 * 3.14159265358979 / 180.0, 1e-9);
  EXPECT_DOUBLE_EQ(cs.swashplate.actuator_azimuth_deg[1], 60.0);
  EXPECT_DOUBLE_EQ(cs.main_actuators[2].natural_frequency_radps, 29.62);
  EXPECT_DOUBLE_EQ(cs.main_actuators[0].rate_limit_per_s, 0.25);
  EXPECT_DOUBLE_EQ(cs.main_actuators[0].position_min, -0.065);
  EXPECT_NEAR(cs.tail_actuator.rate_limit_per_s, 60.0 * 3.14159265358979 / 180.0, 1e-12);
  EXPECT_NEAR(cs.tail_actuator.position_max, 25.0 * 3.14159265358979 / 180.0, 1e-12);
  // The whole file (load_aircraft) accepts the section's keys.
  EXPECT_EQ(load_modified("", ""), "");
}

TEST(AircraftConfig, BadControlSystemValuesAreRefusedWithFileLineKeyAndReason) {
  const std::string wn = control_system_error("natural_frequency_radps = 29.62", "natural_frequency_radps = -29.62");
  EXPECT_TRUE(names_line_and_key(wn, "control_system.main_actuator[0].natural_frequency_radps")) << wn;
  EXPECT_NE(wn.find("must be > 0"), std::string::npos) << wn;
  const std::string rate = control_system_error("rate_limit_degps = 60.0", "rate_limit_degps = 0.0");
  EXPECT_TRUE(names_line_and_key(rate, "control_system.tail_actuator.rate_limit_degps")) << rate;
  const std::string delay = control_system_error("inceptor_delay_s = 0.0", "inceptor_delay_s = 0.004");
  EXPECT_TRUE(names_line_and_key(delay, "control_system.inceptor_delay_s")) << delay;
  EXPECT_NE(delay.find("not a whole number of ticks of 2.6 ms"), std::string::npos) << delay;
  EXPECT_NE(delay.find("0.0026 or 0.0052 s would be"), std::string::npos) << delay;
  const std::string stroke = control_system_error("stroke_m = [-0.065, 0.160]", "stroke_m = [-0.020, 0.160]");
  EXPECT_TRUE(names_line_and_key(stroke, "control_system.main_actuator[0].stroke_m")) << stroke;
  EXPECT_NE(stroke.find("does not reach"), std::string::npos) << stroke;
  const std::string travel = control_system_error("travel_deg = [-9.0, 25.0]", "travel_deg = [-9.0, 20.0]");
  EXPECT_TRUE(names_line_and_key(travel, "control_system.tail_actuator.travel_deg")) << travel;
  const std::string az = control_system_error("azimuth_deg = 60.0", "azimuth_deg = 178.0");
  EXPECT_TRUE(names_line_and_key(az, "control_system.main_actuator[1].azimuth_deg")) << az;
  EXPECT_NE(az.find("too close together"), std::string::npos) << az;
  const std::string zeta = control_system_error("damping_ratio = 0.70", "damping_ratio = 0.0");
  EXPECT_TRUE(names_line_and_key(zeta, "control_system.main_actuator[0].damping_ratio")) << zeta;
  const std::string typo = load_modified("rate_limit_degps = 60.0", "rate_limit_degsp = 60.0");
  EXPECT_NE(typo.find("control_system.tail_actuator.rate_limit_degsp: unknown key"), std::string::npos) << typo;
}

TEST(Rigging, MapsInceptorsToBladeAnglesAndBack) {
  const Params a = test::aw101();
  PilotControls pc;
  pc.collective = 1.0;
  pc.long_cyclic = 1.0;
  pc.lat_cyclic = -1.0;
  pc.pedal = 1.0;
  const BladeAngles b = blade_angles(a.rigging, pc);
  EXPECT_DOUBLE_EQ(b.theta0_rad, a.rigging.collective_high_rad);
  EXPECT_DOUBLE_EQ(b.theta1s_rad, a.rigging.long_cyclic_fwd_rad);
  EXPECT_DOUBLE_EQ(b.theta1c_rad, a.rigging.lat_cyclic_left_rad);
  EXPECT_DOUBLE_EQ(b.tail_collective_rad, a.rigging.pedal_right_rad);
  pc = PilotControls{0.3, -0.2, 0.55, 0.1};
  const PilotControls back = pilot_controls(a.rigging, blade_angles(a.rigging, pc));
  EXPECT_NEAR(back.long_cyclic, 0.3, 1e-12);
  EXPECT_NEAR(back.lat_cyclic, -0.2, 1e-12);
  EXPECT_NEAR(back.collective, 0.55, 1e-12);
  EXPECT_NEAR(back.pedal, 0.1, 1e-12);
  // Inputs beyond the ranges are clamped.
  pc.long_cyclic = 3.0;
  EXPECT_DOUBLE_EQ(blade_angles(a.rigging, pc).theta1s_rad, a.rigging.long_cyclic_fwd_rad);
}

}  // namespace
}  // namespace hsim::heli
