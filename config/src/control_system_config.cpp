#include "config/control_system_config.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string_view>

#include <fmt/format.h>

#include "common/units.hpp"

namespace hsim::config {
namespace {

using units::deg_to_rad;
using units::rad_to_deg;

// One actuator's table. `unit` scales the file's units to the model's (1 for
// metres, deg_to_rad(1) for degrees); `rate_key`, `stroke_key` its spelling.
control_system::ActuatorParams actuator(const Section& s, double unit, std::string_view rate_key,
                                        std::string_view stroke_key) {
  control_system::ActuatorParams a;
  a.natural_frequency_radps = s.number("natural_frequency_radps", Range::positive());
  a.damping_ratio = s.number("damping_ratio", {0.0, 10.0, true, false});
  if (s.has(rate_key)) a.rate_limit_per_s = s.number(rate_key, Range::positive()) * unit;
  if (s.has(stroke_key)) {
    const std::vector<double> v = s.numbers(stroke_key, 2, 2);
    if (!(v[0] < v[1])) s.fail(stroke_key, fmt::format("[{}, {}]: the first must be below the second", v[0], v[1]));
    a.position_min = v[0] * unit;
    a.position_max = v[1] * unit;
  }
  if (auto e = a.validate()) {
    const std::string_view key = e->key == "rate_limit_per_s"        ? rate_key
                                 : e->key.rfind("position_", 0) == 0 ? stroke_key
                                                                     : std::string_view(e->key);
    s.fail(key, e->reason);
  }
  return a;
}

double delay(const Section& s, std::string_view key, std::int64_t& line) {
  line = s.line_of(key);
  return s.number_or(key, 0.0, Range::closed(0.0, 10.0));
}

}  // namespace

std::optional<ControlSystemSpec> read_control_system(const Document& doc, const heli::Rigging& rig) {
  const std::optional<Section> cs = doc.root().optional_section("control_system");
  if (!cs) return std::nullopt;
  ControlSystemSpec spec;
  spec.file = doc.path();
  spec.inceptor_delay_s = delay(*cs, "inceptor_delay_s", spec.inceptor_delay_line);
  spec.actuator_delay_s = delay(*cs, "actuator_delay_s", spec.actuator_delay_line);
  control_system::ControlSystemParams& p = spec.params;

  const Section sw = cs->section("swashplate");
  p.swashplate.pitch_per_m_radpm = deg_to_rad(sw.number("pitch_per_m_deg", Range::positive()));
  p.swashplate.phase_deg = sw.number_or("phase_deg", 0.0, Range::closed(-90.0, 90.0));

  const std::vector<Section> mains = cs->array_of_tables("main_actuator", 3);
  if (mains.size() != 3) {
    mains[3].fail_here(fmt::format("{} main-rotor actuators: the swashplate has exactly three", mains.size()));
  }
  for (std::size_t i = 0; i < 3; ++i) {
    p.swashplate.actuator_azimuth_deg[i] = mains[i].number("azimuth_deg", Range::closed(-360.0, 360.0));
    p.main_actuators[i] = actuator(mains[i], 1.0, "rate_limit_mps", "stroke_m");
  }
  if (auto e = p.swashplate.validate()) {
    if (e->key == "actuator_azimuth_deg") mains[1].fail("azimuth_deg", e->reason);
    sw.fail(e->key == "pitch_per_m" ? "pitch_per_m_deg" : e->key, e->reason);
  }
  const Section tail = cs->section("tail_actuator");
  p.tail_actuator = actuator(tail, deg_to_rad(1.0), "rate_limit_degps", "travel_deg");

  // The strokes must reach whatever the rigging can ask: the extensions are
  // linear in the blade angles, so their extremes are at the rigging's corners.
  const control_system::Swashplate plate(p.swashplate);
  for (std::size_t i = 0; i < 3; ++i) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (double t0 : {rig.collective_low_rad, rig.collective_high_rad}) {
      for (double t1c : {rig.lat_cyclic_left_rad, rig.lat_cyclic_right_rad}) {
        for (double t1s : {rig.long_cyclic_aft_rad, rig.long_cyclic_fwd_rad}) {
          const double h = plate.extensions({t0, t1c, t1s})[i];
          lo = std::min(lo, h);
          hi = std::max(hi, h);
        }
      }
    }
    const control_system::ActuatorParams& a = p.main_actuators[i];
    if (lo < a.position_min - 1e-9 || hi > a.position_max + 1e-9) {
      mains[i].fail("stroke_m", fmt::format("[{:.4f}, {:.4f}] m does not reach [{:.4f}, {:.4f}] m, where the rigging "
                                            "puts this actuator at its controls' corners",
                                            a.position_min, a.position_max, lo, hi));
    }
  }
  const double pl = std::min(rig.pedal_left_rad, rig.pedal_right_rad);
  const double pr = std::max(rig.pedal_left_rad, rig.pedal_right_rad);
  if (pl < p.tail_actuator.position_min - 1e-9 || pr > p.tail_actuator.position_max + 1e-9) {
    tail.fail("travel_deg", fmt::format("[{:.2f}, {:.2f}] deg does not reach the pedals' [{:.2f}, {:.2f}] deg",
                                        rad_to_deg(p.tail_actuator.position_min),
                                        rad_to_deg(p.tail_actuator.position_max), rad_to_deg(pl), rad_to_deg(pr)));
  }
  return spec;
}

control_system::ControlSystemParams ControlSystemSpec::at_step(double dt_s) const {
  control_system::ControlSystemParams p = params;
  std::string why;
  if (!control_system::delay_ticks(inceptor_delay_s, dt_s, p.inceptor_delay_ticks, why)) {
    throw ConfigError(file, inceptor_delay_line, "control_system.inceptor_delay_s", why);
  }
  if (!control_system::delay_ticks(actuator_delay_s, dt_s, p.actuator_delay_ticks, why)) {
    throw ConfigError(file, actuator_delay_line, "control_system.actuator_delay_s", why);
  }
  return p;
}

}  // namespace hsim::config
