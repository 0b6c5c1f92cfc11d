#include "config/contact_config.hpp"

#include <cmath>
#include <set>
#include <string>

#include <fmt/format.h>

#include "common/units.hpp"

namespace hsim::config {

std::vector<contact::LegParams> read_landing_gear(const Section& aircraft_root) {
  const std::vector<Section> tables = aircraft_root.array_of_tables("landing_gear", 1);
  if (tables.size() > contact::kMaxLegs) {
    aircraft_root.fail("landing_gear",
                       fmt::format("at most {} legs are supported (got {})", contact::kMaxLegs, tables.size()));
  }
  std::vector<contact::LegParams> legs;
  std::set<std::string> names;
  for (const Section& s : tables) {
    contact::LegParams p;
    p.name = s.string("name");
    if (p.name.empty()) s.fail("name", "must not be empty");
    if (!names.insert(p.name).second) s.fail("name", fmt::format("duplicate leg name \"{}\"", p.name));

    const std::vector<double> pos = s.numbers("position_body_m", 3, 3, Range::closed(-50.0, 50.0));
    p.position_body_m = contact::Vec3(pos[0], pos[1], pos[2]);
    if (!(pos[2] > 0.0)) {
      s.fail("position_body_m", fmt::format("z = {} m puts the wheel at or above the CG (body z is down; a "
                                            "landing-gear contact point must be below the CG)",
                                            pos[2]));
    }

    p.static_load_N = s.number("static_load_N", Range::positive());
    const double deflection_m = s.number("static_deflection_m", {0.0, 1.0, true, false});
    p.stiffness_N_per_m1p5 = contact::stiffness_from_static(p.static_load_N, deflection_m);

    p.restitution = s.number("restitution", {0.0, 1.0, true, false});
    const std::string hyst = s.choice("hysteresis", {"flores", "exact"}, "flores");
    p.hysteresis = hyst == "exact" ? contact::Hysteresis::kExact : contact::Hysteresis::kFlores;

    p.rolling_friction = s.number_or("rolling_friction", 0.02, Range::closed(0.0, 0.3));
    p.braked_friction = s.number_or("braked_friction", 0.5, Range::closed(0.0, 1.5));
    p.side_friction = s.number_or("side_friction", 0.5, Range::closed(0.0, 1.5));
    p.has_brake = s.boolean_or("has_brake", false);
    if (p.braked_friction < p.rolling_friction) {
      s.fail("braked_friction", fmt::format("{} is below rolling_friction = {}: applying a brake cannot lower the "
                                            "friction along the wheel",
                                            p.braked_friction, p.rolling_friction));
    }
    p.wheel_heading_rad = units::deg_to_rad(s.number_or("wheel_heading_deg", 0.0, Range::closed(-180.0, 180.0)));

    p.tangential_stiffness_N_per_m = s.number_or("tangential_stiffness_N_per_m", 2.0e5, {1.0e3, 1.0e8, false, false});
    const double zeta = s.number_or("tangential_damping_ratio", 1.0, Range::closed(0.0, 5.0));
    const double sprung_mass_kg = p.static_load_N / units::kStandardGravity_mps2;
    p.tangential_damping_Ns_per_m = 2.0 * zeta * std::sqrt(p.tangential_stiffness_N_per_m * sprung_mass_kg);

    p.impact_speed_floor_mps = s.number_or("impact_speed_floor_mps", 0.2, {0.0, 5.0, true, false});
    p.max_entry_depth_m = s.number_or("max_entry_depth_m", 0.1, {0.0, 2.0, true, false});
    if (p.max_entry_depth_m > deflection_m + 0.5) {
      s.fail("max_entry_depth_m", fmt::format("{} m is far beyond the static deflection ({} m): a wheel that deep "
                                              "under the deck is under it, not on it",
                                              p.max_entry_depth_m, deflection_m));
    }
    p.initial_recovery_mps = s.number_or("initial_recovery_mps", 0.1, {0.0, 5.0, true, false});
    legs.push_back(p);
  }

  // The static loads must balance about the CG for the legs' positions:
  // sum(W_i x_i) = sum(W_i y_i) = 0 (vertical loads on a level aircraft).
  double w = 0.0, wx = 0.0, wy = 0.0, x_min = 1e9, x_max = -1e9, y_min = 1e9, y_max = -1e9;
  for (const auto& p : legs) {
    w += p.static_load_N;
    wx += p.static_load_N * p.position_body_m.x();
    wy += p.static_load_N * p.position_body_m.y();
    x_min = std::min(x_min, p.position_body_m.x());
    x_max = std::max(x_max, p.position_body_m.x());
    y_min = std::min(y_min, p.position_body_m.y());
    y_max = std::max(y_max, p.position_body_m.y());
  }
  const double x_cp = wx / w, y_cp = wy / w;
  const double tol_x = 0.02 * (x_max - x_min) + 0.01, tol_y = 0.02 * (y_max - y_min) + 0.01;
  if (std::abs(x_cp) > tol_x || std::abs(y_cp) > tol_y) {
    tables.front().fail("static_load_N",
                        fmt::format("the static loads of the {} legs put their centre of pressure at x = {:.3f} m, "
                                    "y = {:.3f} m from the CG; at rest they must balance about the CG (within "
                                    "{:.3f} m, {:.3f} m)",
                                    legs.size(), x_cp, y_cp, tol_x, tol_y));
  }
  return legs;
}

}  // namespace hsim::config
