// `hsim doublet`: trims, applies a control doublet (open loop, no AFCS) and
// records attitude, rates, speeds and controls: the on- and off-axis checks
// of the reference system's doublet figures.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "common/units.hpp"
#include "config/aircraft_config.hpp"
#include "config/executive_config.hpp"
#include "heli/manoeuvre.hpp"
#include "gnuplot.hpp"

namespace hsim::app {
namespace {

using units::rad_to_deg;

struct Options {
  std::string axis = "longitudinal";
  double speed_kt = 80.0;
  double altitude_ft = 3000.0;
  double amplitude_pct = 10.0;
  double width_s = 1.0;
  double duration_s = 10.0;
  std::string aircraft;
  std::string csv;
  std::string plot;
  bool json = false;
};

double inceptor(const heli::Sample& s, heli::Axis a) {
  switch (a) {
    case heli::Axis::longitudinal: return s.pilot.long_cyclic;
    case heli::Axis::lateral: return s.pilot.lat_cyclic;
    case heli::Axis::collective: return s.pilot.collective;
    case heli::Axis::pedal: return s.pilot.pedal;
  }
  return 0.0;
}

// A flown doublet and what the outputs say of it.
struct Flown {
  heli::Axis axis;
  const heli::Model& model;
  const heli::TrimResult& trim;
  const heli::DoubletResult& d;
  double peak[3] = {0, 0, 0}, when[3] = {0, 0, 0};  // the rates' peaks (change from trim) and their times
};

void write_doublet_csv(const std::string& path, const std::vector<heli::Sample>& ss) {
  std::ofstream f(path);
  f << "time_s,roll_deg,pitch_deg,yaw_deg,p_degps,q_degps,r_degps,u_mps,v_mps,w_mps,airspeed_kt,climb_mps,"
       "long_cyclic,lat_cyclic,collective,pedal,theta0_deg,theta1c_deg,theta1s_deg,tail_collective_deg,rotor_speed_"
       "radps,power_kW\n";
  for (const heli::Sample& s : ss) {
    f << fmt::format(
        "{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},{:.3f},{:.4f},{:.5f},{:.5f},{:.5f},{:."
        "5f},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},{:.1f}\n",
        s.time_s, rad_to_deg(s.roll_rad), rad_to_deg(s.pitch_rad), rad_to_deg(s.yaw_rad),
        rad_to_deg(s.rates_body_radps.x()), rad_to_deg(s.rates_body_radps.y()), rad_to_deg(s.rates_body_radps.z()),
        s.velocity_body_mps.x(), s.velocity_body_mps.y(), s.velocity_body_mps.z(), units::mps_to_kt(s.airspeed_mps),
        s.climb_mps, s.pilot.long_cyclic, s.pilot.lat_cyclic, s.pilot.collective, s.pilot.pedal,
        rad_to_deg(s.controls.theta0_rad), rad_to_deg(s.controls.theta1c_rad), rad_to_deg(s.controls.theta1s_rad),
        rad_to_deg(s.controls.tail_collective_rad), s.rotor_speed_radps, s.power_W / 1e3);
  }
}

// The plot: "" or gnuplot's error.
std::string plot_doublet(const Options& o, const Flown& fl) {
  const heli::Axis axis = fl.axis;
  const auto& ss = fl.d.samples;
  const heli::Sample& s0 = ss.front();
  const heli::Model& model = fl.model;
  std::vector<double> t_s, inc, roll, pitch, yaw, p, q, r, u, v, w;
  for (const heli::Sample& s : ss) {
    t_s.push_back(s.time_s);
    inc.push_back(100.0 * (inceptor(s, axis) - inceptor(s0, axis)));
    roll.push_back(rad_to_deg(s.roll_rad - s0.roll_rad));
    pitch.push_back(rad_to_deg(s.pitch_rad - s0.pitch_rad));
    yaw.push_back(rad_to_deg(std::remainder(s.yaw_rad - s0.yaw_rad, 2.0 * units::kPi)));
    p.push_back(rad_to_deg(s.rates_body_radps.x()));
    q.push_back(rad_to_deg(s.rates_body_radps.y()));
    r.push_back(rad_to_deg(s.rates_body_radps.z()));
    u.push_back(s.velocity_body_mps.x() - s0.velocity_body_mps.x());
    v.push_back(s.velocity_body_mps.y() - s0.velocity_body_mps.y());
    w.push_back(s.velocity_body_mps.z() - s0.velocity_body_mps.z());
  }
  std::vector<Panel> panels;
  panels.push_back(
      {fmt::format("{} input (positive: {})", heli::to_string(axis),
                   axis == heli::Axis::collective ? "up" : (axis == heli::Axis::longitudinal ? "forward" : "right")),
       "time (s)",
       "% of travel",
       {{"inceptor change", t_s, inc}},
       {0.0}});
  panels.push_back({"attitude change from trim",
                    "time (s)",
                    "deg",
                    {{"roll", t_s, roll}, {"pitch", t_s, pitch}, {"yaw", t_s, yaw}},
                    {0.0}});
  panels.push_back(
      {"body rates", "time (s)", "deg/s", {{"p (roll)", t_s, p}, {"q (pitch)", t_s, q}, {"r (yaw)", t_s, r}}, {0.0}});
  panels.push_back({"body velocity change from trim",
                    "time (s)",
                    "m/s",
                    {{"u", t_s, u}, {"v", t_s, v}, {"w (down)", t_s, w}},
                    {0.0}});
  return plot_png(
      o.plot,
      fmt::format("{}: {} doublet {:.0f} %, {:.1f} s, {:.0f} kt, {:.0f} ft (open loop)", model.params().name,
                  heli::to_string(axis), o.amplitude_pct, o.width_s, o.speed_kt, o.altitude_ft),
      panels);
}

nlohmann::json doublet_json(const Options& o, const Flown& fl, const std::string& plot_error) {
  const heli::Axis axis = fl.axis;
  const heli::Model& model = fl.model;
  const heli::TrimResult& trim = fl.trim;
  const heli::DoubletResult& d = fl.d;
  const auto& ss = d.samples;
  const double(&peak)[3] = fl.peak;
  const double(&when)[3] = fl.when;
  nlohmann::json j;
  j["aircraft"] = model.params().name;
  j["axis"] = heli::to_string(axis);
  j["speed_kt"] = o.speed_kt;
  j["altitude_ft"] = o.altitude_ft;
  j["amplitude_pct"] = o.amplitude_pct;
  j["width_s"] = o.width_s;
  j["status"] = heli::to_string(d.status);
  j["trim"] = {{"collective_deg", rad_to_deg(trim.controls.theta0_rad)},
               {"long_cyclic_deg", rad_to_deg(trim.controls.theta1s_rad)},
               {"lat_cyclic_deg", rad_to_deg(trim.controls.theta1c_rad)},
               {"tail_collective_deg", rad_to_deg(trim.controls.tail_collective_rad)},
               {"pitch_deg", rad_to_deg(trim.pitch_rad)},
               {"roll_deg", rad_to_deg(trim.roll_rad)}};
  j["peak_rates_degps"] = {{"p", rad_to_deg(peak[0])}, {"q", rad_to_deg(peak[1])}, {"r", rad_to_deg(peak[2])}};
  j["peak_times_s"] = {{"p", when[0]}, {"q", when[1]}, {"r", when[2]}};
  nlohmann::json arr = nlohmann::json::array();
  for (const heli::Sample& s : ss) {
    arr.push_back({{"time_s", s.time_s},
                   {"roll_deg", rad_to_deg(s.roll_rad)},
                   {"pitch_deg", rad_to_deg(s.pitch_rad)},
                   {"yaw_deg", rad_to_deg(s.yaw_rad)},
                   {"p_degps", rad_to_deg(s.rates_body_radps.x())},
                   {"q_degps", rad_to_deg(s.rates_body_radps.y())},
                   {"r_degps", rad_to_deg(s.rates_body_radps.z())},
                   {"u_mps", s.velocity_body_mps.x()},
                   {"v_mps", s.velocity_body_mps.y()},
                   {"w_mps", s.velocity_body_mps.z()},
                   {"airspeed_kt", units::mps_to_kt(s.airspeed_mps)},
                   {"long_cyclic", s.pilot.long_cyclic},
                   {"lat_cyclic", s.pilot.lat_cyclic},
                   {"collective", s.pilot.collective},
                   {"pedal", s.pilot.pedal}});
  }
  j["samples"] = arr;
  if (!o.plot.empty()) j["plot"] = plot_error.empty() ? o.plot : "failed: " + plot_error;
  return j;
}

void print_doublet(const Options& o, const Flown& fl, const std::string& plot_error) {
  const heli::Axis axis = fl.axis;
  const heli::Model& model = fl.model;
  const heli::TrimResult& trim = fl.trim;
  const heli::DoubletResult& d = fl.d;
  const auto& ss = d.samples;
  const heli::Sample& s0 = ss.front();
  const double(&peak)[3] = fl.peak;
  const double(&when)[3] = fl.when;
  std::printf("%s: %s doublet, %+.0f %% then %+.0f %% of travel, %.1f s each, from trim at %.0f kt, %.0f ft\n",
              model.params().name.c_str(), heli::to_string(axis), o.amplitude_pct, -o.amplitude_pct, o.width_s,
              o.speed_kt, o.altitude_ft);
  std::printf("  trim: collective %.2f, long %.2f, lat %.2f, tail %.2f deg; pitch %.2f, roll %.2f deg\n",
              rad_to_deg(trim.controls.theta0_rad), rad_to_deg(trim.controls.theta1s_rad),
              rad_to_deg(trim.controls.theta1c_rad), rad_to_deg(trim.controls.tail_collective_rad),
              rad_to_deg(trim.pitch_rad), rad_to_deg(trim.roll_rad));
  std::printf("  peak rate change (deg/s, at s): p %+.2f (%.2f)  q %+.2f (%.2f)  r %+.2f (%.2f)\n", rad_to_deg(peak[0]),
              when[0], rad_to_deg(peak[1]), when[1], rad_to_deg(peak[2]), when[2]);
  const heli::Sample& e = ss.back();
  std::printf("  at %.1f s: roll %+.1f, pitch %+.1f, yaw %+.1f deg from trim; airspeed %.1f kt; status %s\n", e.time_s,
              rad_to_deg(e.roll_rad - s0.roll_rad), rad_to_deg(e.pitch_rad - s0.pitch_rad),
              rad_to_deg(std::remainder(e.yaw_rad - s0.yaw_rad, 2.0 * units::kPi)), units::mps_to_kt(e.airspeed_mps),
              heli::to_string(d.status));
  if (!o.csv.empty()) std::printf("  time history: %s\n", o.csv.c_str());
  if (!o.plot.empty())
    std::printf("  plot: %s\n", plot_error.empty() ? o.plot.c_str() : ("failed: " + plot_error).c_str());
}

void run_doublet(const Options& o) {
  heli::Axis axis;
  if (!heli::parse_axis(o.axis, axis))
    throw std::runtime_error("--axis must be longitudinal, lateral, collective or pedal");
  const std::string path = o.aircraft.empty() ? config::default_aircraft_path() : o.aircraft;
  const heli::Model model(config::load_aircraft(path));
  heli::TrimTarget t;
  t.speed_kt = o.speed_kt;
  t.altitude_m = units::ft_to_m(o.altitude_ft);
  const heli::TrimResult trim = heli::trim(model, t);
  if (!trim.converged) {
    std::fprintf(stderr, "hsim doublet: no trim at %.0f kt, %.0f ft: %s\n", o.speed_kt, o.altitude_ft,
                 trim.message.c_str());
    exit_code() = 3;
    return;
  }
  heli::DoubletSpec spec;
  spec.axis = axis;
  spec.amplitude = o.amplitude_pct / 100.0;
  spec.width_s = o.width_s;
  spec.start_s = 1.0;
  spec.duration_s = o.duration_s;
  const heli::DoubletResult d = heli::fly_doublet(model, trim, t, spec);
  const auto& ss = d.samples;
  if (ss.empty()) throw std::runtime_error("no samples recorded");
  const heli::Sample& s0 = ss.front();

  Flown fl{axis, model, trim, d};
  // Peaks of the rates during the doublet and one width after it.
  for (const heli::Sample& s : ss) {
    if (s.time_s < spec.start_s || s.time_s > spec.start_s + 3.0 * spec.width_s) continue;
    for (int k = 0; k < 3; ++k) {
      const double v = s.rates_body_radps(k) - s0.rates_body_radps(k);
      if (std::fabs(v) > std::fabs(fl.peak[k])) fl.peak[k] = v, fl.when[k] = s.time_s;
    }
  }
  if (!o.csv.empty()) write_doublet_csv(o.csv, ss);
  const std::string plot_error = o.plot.empty() ? std::string() : plot_doublet(o, fl);
  if (o.json) {
    std::cout << doublet_json(o, fl, plot_error).dump(1) << "\n";
  } else {
    print_doublet(o, fl, plot_error);
  }
  if (d.status != heli::Status::ok || !plot_error.empty()) exit_code() = 3;
}

void add_doublet(CLI::App& app) {
  static Options o;
  auto* cmd = app.add_subcommand("doublet", "Trim, apply a control doublet and record the response");
  cmd->add_option("--axis", o.axis, "longitudinal | lateral | collective | pedal")->required();
  cmd->add_option("--speed-kt", o.speed_kt, "Trim airspeed, knots (default 80)")->check(CLI::NonNegativeNumber);
  cmd->add_option("--altitude-ft", o.altitude_ft, "Pressure altitude, feet (default 3000)")
      ->check(CLI::Range(-2000.0, 20000.0));
  cmd->add_option("--amplitude-pct", o.amplitude_pct, "Doublet amplitude, percent of inceptor travel (default 10)")
      ->check(CLI::Range(0.0, 100.0));
  cmd->add_option("--width-s", o.width_s, "Width of each half of the doublet, seconds (default 1)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--duration-s", o.duration_s, "Record length, seconds (default 10)")->check(CLI::PositiveNumber);
  cmd->add_option("--aircraft", o.aircraft, "Aircraft file (default: config/aircraft/aw101.toml)");
  cmd->add_option("--csv", o.csv, "Write the time history as CSV");
  cmd->add_option("--plot", o.plot, "Write a PNG plot (gnuplot)");
  cmd->add_flag("--json", o.json, "Machine-readable output");
  cmd->callback([] { run_doublet(o); });
}

const Registrar kRegister{"doublet", 31, &add_doublet};
}  // namespace
}  // namespace hsim::app
