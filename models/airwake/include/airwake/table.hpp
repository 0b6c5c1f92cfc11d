#pragma once
// A ship's airwake as a table: the mean air velocity relative to the ship,
// normalised by the wind over deck's speed, and the turbulence intensity, on
// a regular grid in ship axes, one grid per wind-over-deck angle. Looked up
// by trilinear interpolation in space and linear in angle; see
// models/airwake/README.md for what happens outside the table.
#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "common/frames.hpp"

namespace hsim::airwake {

using frames::Vec3;

// A uniformly spaced axis.
struct Axis {
  double first = 0.0;
  double step = 1.0;
  std::size_t count = 0;
  double last() const noexcept { return first + step * static_cast<double>(count - 1); }
};

// One grid point: the air's velocity relative to the ship over the wind over
// deck's speed U (ship axes FRD: x to the bow, y to starboard, z down), and
// the turbulence intensity sigma / U (each component's standard deviation).
struct Cell {
  float u = 0.0F, v = 0.0F, w = 0.0F, intensity = 0.0F;
};

struct TableData {
  std::string name;
  // Grid in ship axes, m from the ship's reference point (midship, the
  // waterline), the frame of the ship file's [deck] keys.
  Axis x, y, z;
  // Wind over deck: the direction it comes from, deg from the bow, positive
  // from starboard (a green wind), strictly increasing.
  std::vector<double> angles_deg;
  // A symmetric ship: only angles >= 0 are given (the first is 0); a wind
  // from port is the mirror image (y -> -y, v -> -v).
  bool mirror = false;
  // nx * ny * nz cells per angle: index ((a * nz + k) * ny + j) * nx + i.
  std::vector<Cell> cells;
  // Outside the table: the free stream's turbulence intensity; the table's
  // wake fades into the free stream over these distances beyond its box and
  // beyond its last angle.
  double free_intensity = 0.0;
  double edge_blend_m = 10.0;
  double angle_fade_deg = 15.0;
};

// The first thing wrong with a table ("cells[123]: intensity is NaN"), or none.
std::optional<std::string> validate(const TableData& t);

// The free stream's normalised velocity relative to the ship for a wind over
// deck from `angle_rad` (from the bow, positive from starboard): (-cos, -sin, 0).
Vec3 free_stream(double angle_rad) noexcept;

// What the table gives at a point: the velocity relative to the ship minus
// the free stream's (normalised by U, ship axes) and the turbulence intensity.
struct Sample {
  Vec3 velocity_perturbation = Vec3::Zero();
  double intensity = 0.0;
  double wake_weight = 0.0;  // 1 inside the box at a tabulated angle, fading to 0 outside
};

class Table {
 public:
  // Throws std::invalid_argument with validate()'s reason.
  explicit Table(TableData data);

  // The angle's interpolation, worked out once for many points.
  struct AtAngle {
    std::size_t slice0 = 0, slice1 = 0;
    float t = 0.0F;            // weight of slice1
    double fade = 0.0;         // 1 within the tabulated angles, to 0 over angle_fade_deg beyond them
    bool mirrored = false;     // a port wind read from the starboard table
    Vec3 free = Vec3::Zero();  // free_stream(angle)
  };
  AtAngle at_angle(double angle_rad) const noexcept;

  // Never allocates or throws.
  Sample sample(const AtAngle& a, const Vec3& p_ship_m) const noexcept;
  // The normalised velocity relative to the ship (free stream plus the
  // perturbation) and the intensity: what a plot or a test reads.
  Cell normalised(double angle_rad, const Vec3& p_ship_m) const noexcept;

  const TableData& data() const noexcept { return d_; }

 private:
  TableData d_;  // cells hold perturbations from each angle's free stream
  std::array<double, 3> inv_step_{};
};

}  // namespace hsim::airwake
