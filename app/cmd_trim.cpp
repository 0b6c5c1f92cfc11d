// `hsim trim`: trims the helicopter model (PID chain in closed loop with the
// model, models/heli/README.md) at one speed or over a sweep, and prints the
// controls, attitude, power and rotor state of each point.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "common/units.hpp"
#include "config/aircraft_config.hpp"
#include "config/executive_config.hpp"
#include "heli/trim.hpp"

namespace hsim::app {
namespace {

struct Options {
  double speed_kt = 0.0;
  double altitude_ft = 0.0;
  double heading_deg = 0.0;
  double climb_fpm = 0.0;
  std::string aircraft;
  std::string sweep;
  bool json = false;
};

std::vector<double> parse_sweep(const std::string& s) {
  double a = 0, b = 0, d = 0;
  char c1 = 0, c2 = 0;
  std::istringstream in(s);
  if (!(in >> a >> c1 >> b >> c2 >> d) || c1 != ':' || c2 != ':' || !(d > 0) || b < a)
    throw std::runtime_error("--sweep must be V0:V1:dV with V1 >= V0 and dV > 0 (got \"" + s + "\")");
  std::vector<double> v;
  for (int i = 0; a + i * d <= b + 1e-9; ++i) v.push_back(a + i * d);
  return v;
}

nlohmann::json point_json(const heli::TrimResult& r, double speed_kt) {
  using units::rad_to_deg;
  nlohmann::json j;
  j["speed_kt"] = speed_kt;
  j["converged"] = r.converged;
  j["collective_deg"] = rad_to_deg(r.controls.theta0_rad);
  j["long_cyclic_deg"] = rad_to_deg(r.controls.theta1s_rad);
  j["lat_cyclic_deg"] = rad_to_deg(r.controls.theta1c_rad);
  j["tail_collective_deg"] = rad_to_deg(r.controls.tail_collective_rad);
  j["pitch_deg"] = rad_to_deg(r.pitch_rad);
  j["roll_deg"] = rad_to_deg(r.roll_rad);
  j["power_kW"] = r.averaged.total_shaft_power_W / 1e3;
  j["main_rotor_power_kW"] = r.averaged.main_rotor_power_W / 1e3;
  j["tail_rotor_power_kW"] = r.averaged.tail_rotor_power_W / 1e3;
  j["thrust_N"] = r.averaged.thrust_N;
  j["coning_deg"] = rad_to_deg(r.averaged.coning_rad);
  j["inflow_ratio"] = r.averaged.inflow_ratio;
  j["rotor_speed_radps"] = r.averaged.rotor_speed_radps;
  j["stabilizer_downwash_mps"] = r.averaged.stabilizer_downwash_mps;
  j["stabilizer_in_wake"] = r.averaged.stabilizer_in_wake;
  j["stabilizer_angle_of_attack_deg"] = rad_to_deg(r.averaged.stabilizer_angle_of_attack_rad);
  return j;
}

void run_trim(const Options& o) {
  const std::string path = o.aircraft.empty() ? config::default_aircraft_path() : o.aircraft;
  const heli::Model model(config::load_aircraft(path));
  const std::vector<double> speeds = o.sweep.empty() ? std::vector<double>{o.speed_kt} : parse_sweep(o.sweep);
  nlohmann::json all = nlohmann::json::array();
  if (!o.json) {
    std::printf("%s, %.0f ft, heading %.0f deg, climb %.0f ft/min (%s)\n", model.params().name.c_str(), o.altitude_ft,
                o.heading_deg, o.climb_fpm, path.c_str());
    std::printf("%6s %4s %7s %7s %7s %7s %6s %6s %7s %7s %6s %8s %6s %7s %7s %6s %5s %6s\n", "kt", "ok", "coll", "long",
                "lat", "tail", "pitch", "roll", "P kW", "Pmr kW", "Ptr kW", "T N", "cone", "lambda", "Omega", "hs a",
                "wake", "hs dw");
  }
  bool all_ok = true;
  for (double v : speeds) {
    heli::TrimTarget t;
    t.speed_kt = v;
    t.altitude_m = units::ft_to_m(o.altitude_ft);
    t.heading_rad = units::deg_to_rad(o.heading_deg);
    t.climb_mps = o.climb_fpm * units::kMpsPerFpm;
    const heli::TrimResult r = heli::trim(model, t);
    all_ok = all_ok && r.converged;
    const nlohmann::json j = point_json(r, v);
    all.push_back(j);
    if (!o.json) {
      std::printf(
          "%6.1f %4s %7.2f %7.2f %7.2f %7.2f %6.2f %6.2f %7.0f %7.0f %6.0f %8.0f %6.2f %7.4f %7.3f %6.1f %5.2f "
          "%6.2f%s\n",
          v, r.converged ? "yes" : "NO", j["collective_deg"].get<double>(), j["long_cyclic_deg"].get<double>(),
          j["lat_cyclic_deg"].get<double>(), j["tail_collective_deg"].get<double>(), j["pitch_deg"].get<double>(),
          j["roll_deg"].get<double>(), j["power_kW"].get<double>(), j["main_rotor_power_kW"].get<double>(),
          j["tail_rotor_power_kW"].get<double>(), j["thrust_N"].get<double>(), j["coning_deg"].get<double>(),
          j["inflow_ratio"].get<double>(), j["rotor_speed_radps"].get<double>(),
          j["stabilizer_angle_of_attack_deg"].get<double>(), j["stabilizer_in_wake"].get<double>(),
          j["stabilizer_downwash_mps"].get<double>(), r.converged ? "" : fmt::format("  ({})", r.message).c_str());
      std::fflush(stdout);
    }
  }
  if (o.json)
    std::cout << (o.sweep.empty() ? all[0] : all).dump(2) << "\n";
  else
    std::printf(
        "angles in deg (blade pitch at 0.75 R; long = theta1s, lat = theta1c, rotor azimuth convention); hs a: the\n"
        "horizontal stabilizer's angle of attack, wake: how far it is in the main rotor's wake (0-1), hs dw: the\n"
        "wake's downwash on it, m/s\n");
  if (!all_ok) exit_code() = 3;
}

void add_trim(CLI::App& app) {
  static Options o;
  auto* cmd = app.add_subcommand("trim", "Trim the helicopter model at a speed (or over a sweep of speeds)");
  cmd->add_option("--speed-kt", o.speed_kt, "True airspeed, knots")->check(CLI::NonNegativeNumber);
  cmd->add_option("--altitude-ft", o.altitude_ft, "Pressure altitude (ISA), feet")->check(CLI::Range(-2000.0, 20000.0));
  cmd->add_option("--aircraft", o.aircraft, "Aircraft file (default: config/aircraft/aw101.toml)");
  cmd->add_option("--heading-deg", o.heading_deg, "Heading, degrees");
  cmd->add_option("--climb-fpm", o.climb_fpm, "Climb rate, feet per minute");
  cmd->add_option("--sweep", o.sweep, "Speed sweep V0:V1:dV in knots (e.g. 0:140:10)");
  cmd->add_flag("--json", o.json, "Machine-readable output");
  cmd->callback([] { run_trim(o); });
}

const Registrar kRegister{"trim", 30, &add_trim};
}  // namespace
}  // namespace hsim::app
