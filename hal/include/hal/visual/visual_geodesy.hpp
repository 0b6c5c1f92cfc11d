#pragma once
// From hsim's world frame to the globe, for image generators that place
// things by latitude, longitude and altitude.
//
// hsim simulates on a flat world: NED axes with the origin on the mean sea
// surface, gravity along +z everywhere. The mapping to the globe is the
// flat-earth (local tangent plane) approximation with the WGS-84 radii of
// curvature at the origin:
//
//   lat = lat0 + north / (R_M(lat0) + h0)
//   lon = lon0 + east  / ((R_N(lat0) + h0) cos lat0)
//   alt = h0 - down
//
//   R_N = a / sqrt(1 - e^2 sin^2 lat0)               (prime vertical)
//   R_M = a (1 - e^2) / (1 - e^2 sin^2 lat0)^(3/2)   (meridian)
//   a = 6 378 137 m, f = 1 / 298.257 223 563          (NIMA TR8350.2, 2000, table 3.1)
//
// The altitude is exactly the simulated height, so hsim's sea surface lands on
// the image generator's sea level at any distance (an exact tangent-plane to
// ECEF conversion would lift a point 5 km away by d^2 / 2R = 2 m). Euler
// angles are passed unchanged: the meridian convergence over the few
// kilometres of a deck-landing task (east * tan(lat) / R, 0.05 deg at 5 km
// and 45 deg latitude) is neglected, as in the position mapping.
#include <array>

#include "hal/visual/visual_frame.hpp"

namespace hsim::hal {

// Where and when the simulated world is: the geodetic point of its origin
// and the UTC of sim time 0 (for the image generators' sun and stars).
struct VisualOrigin {
  double latitude_rad = 0.0;
  double longitude_rad = 0.0;
  double altitude_m = 0.0;     // height of the world origin (the mean sea surface) above the ellipsoid
  double utc_at_zero_s = 0.0;  // seconds since 1970-01-01T00:00:00Z at sim time 0
};

struct Geodetic {
  double latitude_rad = 0.0;
  double longitude_rad = 0.0;
  double altitude_m = 0.0;
};

inline constexpr double kWgs84A_m = 6378137.0;
inline constexpr double kWgs84F = 1.0 / 298.257223563;

Geodetic geodetic_from_ned(const VisualOrigin& origin, const std::array<double, 3>& ned_m) noexcept;

// WGS-84 geodetic to earth-centred earth-fixed (x through lon 0 on the equator,
// z through the north pole), metres.
std::array<double, 3> ecef_from_geodetic(const Geodetic& g) noexcept;

// Quaternions w, x, y, z (Hamilton product, active rotation).
std::array<double, 4> quat_multiply(const std::array<double, 4>& a, const std::array<double, 4>& b) noexcept;
// Rotation that maps local NED vectors at (lat, lon) to ECEF vectors:
// Rz(lon) * Ry(-pi/2 - lat).
std::array<double, 4> quat_ecef_from_ned(double latitude_rad, double longitude_rad) noexcept;
// Angle-axis vector (unit axis times angle in [0, pi]).
std::array<double, 3> quat_angle_axis(const std::array<double, 4>& q) noexcept;
// Aerospace 3-2-1 Euler angles of q_world_body: roll, pitch, yaw.
std::array<double, 3> euler_from_quat(const std::array<double, 4>& q) noexcept;
// v_world = q * v_body.
std::array<double, 3> quat_rotate(const std::array<double, 4>& q, const std::array<double, 3>& v) noexcept;
std::array<double, 3> quat_rotate_inverse(const std::array<double, 4>& q, const std::array<double, 3>& v) noexcept;

// Fills the derived fields of a frame from its primary ones: the UTC of its
// sim time; latitude,
// longitude and altitude of the helicopter and the ship from their NED
// positions; Euler angles from the quaternions; the HUD's vertical speed,
// distance and bearing to the landing spot. Everything else is the caller's.
void complete_visual_frame(VisualFrame& frame, const VisualOrigin& origin) noexcept;

}  // namespace hsim::hal
