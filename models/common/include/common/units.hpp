#pragma once
// Unit conversions and physical constants used across the models. Quantities
// carry their unit in their name (radius_m, omega_radps); conversions happen
// at the edges (config, CLI, reports) through these constants.
#include <numbers>

namespace hsim::units {

inline constexpr double kPi = std::numbers::pi;
inline constexpr double kDegPerRad = 180.0 / kPi;
inline constexpr double kRadPerDeg = kPi / 180.0;
inline constexpr double kMetresPerFoot = 0.3048;          // exact (1959 agreement)
inline constexpr double kMetresPerNauticalMile = 1852.0;  // exact
inline constexpr double kMpsPerKnot = 1852.0 / 3600.0;
inline constexpr double kMpsPerFpm = 0.3048 / 60.0;
inline constexpr double kWattsPerHp = 745.6998715822702;  // mechanical horsepower
inline constexpr double kStandardGravity_mps2 = 9.80665;  // exact (CGPM 1901)

constexpr double deg_to_rad(double d) noexcept { return d * kRadPerDeg; }
constexpr double rad_to_deg(double r) noexcept { return r * kDegPerRad; }
constexpr double kt_to_mps(double kt) noexcept { return kt * kMpsPerKnot; }
constexpr double mps_to_kt(double v) noexcept { return v / kMpsPerKnot; }
constexpr double ft_to_m(double ft) noexcept { return ft * kMetresPerFoot; }
constexpr double m_to_ft(double m) noexcept { return m / kMetresPerFoot; }

}  // namespace hsim::units
