#include "config/aircraft_config.hpp"

#include <algorithm>
#include <cmath>
#include <string_view>

#include <fmt/format.h>

#include "common/units.hpp"
#include "config/control_system_config.hpp"

namespace hsim::config {
namespace {

using units::deg_to_rad;

heli::Vec3 vec3(const Section& s, std::string_view key) {
  const std::vector<double> v = s.numbers(key, 3, 3);
  return {v[0], v[1], v[2]};
}

heli::Surface surface(const Section& s) {
  heli::Surface out;
  out.position_body_m = vec3(s, "position_body_m");
  out.area_m2 = s.number("area_m2", Range::non_negative());
  out.aspect_ratio = s.number_or("aspect_ratio", 4.0, Range::positive());
  out.incidence_rad = deg_to_rad(s.number_or("incidence_deg", 0.0, Range::closed(-30, 30)));
  return out;
}

}  // namespace

heli::Params read_aircraft(const Document& doc) {
  const Section root = doc.root();
  heli::Params p;
  if (auto a = root.optional_section("aircraft")) p.name = a->string_or("name", "");

  const Section f = root.section("fuselage");
  p.fuselage.mass_kg = f.number("mass_kg", Range::positive());
  p.fuselage.ixx_kgm2 = f.number("ixx_kgm2", Range::positive());
  p.fuselage.iyy_kgm2 = f.number("iyy_kgm2", Range::positive());
  p.fuselage.izz_kgm2 = f.number("izz_kgm2", Range::positive());
  p.fuselage.ixz_kgm2 = f.number_or("ixz_kgm2", 0.0);
  p.fuselage.drag_area_x_m2 = f.number("drag_area_x_m2", Range::non_negative());
  p.fuselage.drag_area_y_m2 = f.number("drag_area_y_m2", Range::non_negative());
  p.fuselage.drag_area_z_m2 = f.number("drag_area_z_m2", Range::non_negative());
  p.fuselage.aero_reference_body_m =
      f.has("aero_reference_body_m") ? vec3(f, "aero_reference_body_m") : heli::Vec3::Zero();
  p.fuselage.wake_download_factor = f.number_or("wake_download_factor", 0.0, Range::closed(0, 2));

  const Section m = root.section("main_rotor");
  heli::MainRotor& r = p.main_rotor;
  r.blade_count = static_cast<int>(m.integer("blade_count", 2, heli::kMaxBlades));
  r.radius_m = m.number("radius_m", Range::positive());
  r.chord_m = m.number("chord_m", Range::positive());
  r.root_cutout_m = m.number("root_cutout_m", Range::non_negative());
  r.hinge_offset_m = m.number("hinge_offset_m", Range::non_negative());
  r.twist_rad = deg_to_rad(m.number("twist_deg", Range::closed(-35, 35)));
  r.omega_nominal_radps = m.number("omega_nominal_radps", Range::positive());
  r.rotation = m.choice("rotation", {"counterclockwise", "clockwise"}, "counterclockwise") == "clockwise" ? -1 : 1;
  r.shaft_tilt_fwd_rad = deg_to_rad(m.number_or("shaft_tilt_fwd_deg", 0.0, Range::closed(-20, 20)));
  r.hub_position_body_m = vec3(m, "hub_position_body_m");
  r.stations = static_cast<int>(m.integer_or("stations", 4, 1, heli::kMaxStations));
  r.tip_loss_factor = m.number_or("tip_loss_factor", 0.97, Range{0.8, 1.0, true, false});
  r.drag_increment = m.number_or("drag_increment", 0.0, Range::closed(0, 0.1));
  r.induced_power_factor = m.number_or("induced_power_factor", 1.0, Range::closed(1.0, 1.5));
  r.blade_mass_kg = m.number("blade_mass_kg", Range::positive());
  const double span = r.radius_m - r.hinge_offset_m;
  // Defaults: a uniform blade from the hinge to the tip.
  r.blade_first_moment_kgm = m.number_or("blade_first_moment_kgm", r.blade_mass_kg * span / 2.0, Range::positive());
  r.blade_flap_inertia_kgm2 =
      m.number_or("blade_flap_inertia_kgm2", r.blade_mass_kg * span * span / 3.0, Range::positive());
  r.flap_spring_Nmprad = m.number_or("flap_spring_Nmprad", 0.0, Range::non_negative());
  r.lag_spring_Nmprad = m.number_or("lag_spring_Nmprad", 0.0, Range::non_negative());
  r.lag_damper_Nmsprad = m.number("lag_damper_Nmsprad", Range::non_negative());
  r.delta3_rad = deg_to_rad(m.number_or("delta3_deg", 0.0, Range::closed(-70, 70)));
  r.drivetrain_inertia_kgm2 = m.number("drivetrain_inertia_kgm2", Range::positive());
  r.ground_effect = m.boolean_or("ground_effect", true);

  const Section t = root.section("tail_rotor");
  heli::TailRotor& tr = p.tail_rotor;
  tr.radius_m = t.number("radius_m", Range::positive());
  tr.solidity = t.number("solidity", Range{0.0, 1.0, true, true});
  tr.lift_slope_prad = t.number_or("lift_slope_prad", 5.73, Range{0.0, 7.5, true, true});
  tr.twist_rad = deg_to_rad(t.number_or("twist_deg", 0.0, Range::closed(-35, 35)));
  tr.tip_loss_factor = t.number_or("tip_loss_factor", 0.97, Range{0.8, 1.0, true, false});
  tr.profile_drag_coefficient = t.number_or("profile_drag_coefficient", 0.01, Range::closed(0, 0.1));
  tr.speed_ratio = t.number("speed_ratio", Range::positive());
  tr.position_body_m = vec3(t, "position_body_m");
  tr.cant_rad = deg_to_rad(t.number_or("cant_deg", 0.0, Range::closed(-45, 45)));
  tr.inflow_time_constant_s = t.number_or("inflow_time_constant_s", 0.05, Range::positive());
  tr.blade_count = static_cast<int>(t.integer_or("blade_count", 4, 1, 8));

  const Section hs = root.section("horizontal_stabilizer");
  p.horizontal_stabilizer = surface(hs);
  p.horizontal_stabilizer.main_rotor_wake_factor = hs.number_or("main_rotor_wake_factor", 0.0, Range::closed(0.0, 2.0));
  p.vertical_stabilizer = surface(root.section("vertical_stabilizer"));

  const Section e = root.section("engines");
  p.engines.count = static_cast<int>(e.integer("count", 1, heli::kMaxEngines));
  p.engines.max_power_W = 1e3 * e.number("max_power_kW", Range::positive());
  p.engines.time_constant_s = e.number("time_constant_s", Range::positive());
  p.engines.governor_kp_Nmsprad = e.number("governor_kp_Nmsprad", Range::non_negative());
  p.engines.governor_ki_Nmprad = e.number("governor_ki_Nmprad", Range::non_negative());

  const Section g = root.section("rigging");
  heli::Rigging& rig = p.rigging;
  rig.collective_low_rad = deg_to_rad(g.number("collective_low_deg", Range::closed(-20, 40)));
  rig.collective_high_rad = deg_to_rad(g.number("collective_high_deg", Range::closed(-20, 40)));
  rig.long_cyclic_aft_rad = deg_to_rad(g.number("long_cyclic_aft_deg", Range::closed(-30, 30)));
  rig.long_cyclic_fwd_rad = deg_to_rad(g.number("long_cyclic_fwd_deg", Range::closed(-30, 30)));
  rig.lat_cyclic_left_rad = deg_to_rad(g.number("lat_cyclic_left_deg", Range::closed(-30, 30)));
  rig.lat_cyclic_right_rad = deg_to_rad(g.number("lat_cyclic_right_deg", Range::closed(-30, 30)));
  rig.pedal_left_rad = deg_to_rad(g.number("pedal_left_deg", Range::closed(-45, 45)));
  rig.pedal_right_rad = deg_to_rad(g.number("pedal_right_deg", Range::closed(-45, 45)));

  // [[landing_gear]]: only name and position here; the contact model's reader
  // owns the other keys of these tables.
  for (const Section& leg : root.array_of_tables("landing_gear", 0)) {
    heli::GearPoint gp;
    gp.name = leg.string("name");
    gp.position_body_m = vec3(leg, "position_body_m");
    p.landing_gear.push_back(gp);
  }

  // [cockpit]: the pilot's eye point for a viewer. Without it, over the
  // foremost wheel on the centreline, 2.5 m above its contact point.
  if (auto c = root.optional_section("cockpit")) {
    p.cockpit.pilot_eye_body_m = vec3(*c, "pilot_eye_body_m");
  } else if (!p.landing_gear.empty()) {
    const auto nose = std::max_element(p.landing_gear.begin(), p.landing_gear.end(), [](const auto& a, const auto& b) {
      return a.position_body_m.x() < b.position_body_m.x();
    });
    p.cockpit.pilot_eye_body_m = {nose->position_body_m.x(), 0.0, nose->position_body_m.z() - 2.5};
  }

  if (auto err = heli::validate(p)) {
    // Map the dotted key back to its section for the line number.
    const std::string& key = err->key;
    const auto dot = key.rfind('.');
    const std::string sec = dot == std::string::npos ? "" : key.substr(0, dot);
    const std::string leaf = dot == std::string::npos ? key : key.substr(dot + 1);
    std::int64_t line = 1;
    if (sec.rfind("landing_gear[", 0) == 0) {
      const auto idx = static_cast<std::size_t>(std::stoul(sec.substr(13)));
      const auto legs = root.array_of_tables("landing_gear", 0);
      if (idx < legs.size()) line = legs[idx].line_of(leaf);
    } else if (!sec.empty() && root.has(sec)) {
      line = root.section(sec).line_of(leaf);
    }
    throw ConfigError(doc.path(), line, key, err->reason);
  }
  return p;
}

heli::Params load_aircraft(const std::string& path) {
  Document doc(path);
  heli::Params p = read_aircraft(doc);
  (void)read_control_system(doc, p.rigging);  // validated (and its keys read) even where it is not flown
  // Keys of [[landing_gear]] tables other than name and position_body_m
  // belong to the contact model, whose reader is not run here. Mark them read
  // (touching a key marks it, whatever its type) so that finish() still
  // rejects misspelt keys everywhere else in the file.
  const toml::table raw = toml::parse_file(path);
  if (const toml::array* legs = raw["landing_gear"].as_array(); legs != nullptr && legs->is_array_of_tables()) {
    const auto sections = doc.root().array_of_tables("landing_gear", 0);
    for (std::size_t i = 0; i < legs->size() && i < sections.size(); ++i) {
      for (const auto& [k, node] : *legs->get(i)->as_table()) {
        (void)node;
        try {
          (void)sections[i].number(k.str());
        } catch (const ConfigError&) {
        }
      }
    }
  }
  doc.finish();
  return p;
}

}  // namespace hsim::config
