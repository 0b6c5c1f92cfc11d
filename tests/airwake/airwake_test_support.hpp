#pragma once
// Small airwake tables built in code for the tests.
#include <cmath>
#include <functional>

#include "airwake/table.hpp"

namespace hsim::airwake::test {

// A table over x in [-60, -20], y in [-10, 10], z in [-20, -4] (2 m), at the
// given angles, with each cell from f(angle_deg, x, y, z).
inline TableData make_table(std::vector<double> angles, bool mirror,
                            const std::function<Cell(double, double, double, double)>& f) {
  TableData t;
  t.name = "test";
  t.x = {-60.0, 2.0, 21};
  t.y = {-10.0, 2.0, 11};
  t.z = {-20.0, 2.0, 9};
  t.angles_deg = std::move(angles);
  t.mirror = mirror;
  for (double a : t.angles_deg) {
    for (std::size_t k = 0; k < t.z.count; ++k) {
      for (std::size_t j = 0; j < t.y.count; ++j) {
        for (std::size_t i = 0; i < t.x.count; ++i) {
          t.cells.push_back(f(a, t.x.first + t.x.step * static_cast<double>(i),
                              t.y.first + t.y.step * static_cast<double>(j),
                              t.z.first + t.z.step * static_cast<double>(k)));
        }
      }
    }
  }
  return t;
}

// The free stream at an angle, as a cell.
inline Cell free_cell(double angle_deg, float intensity = 0.0F) {
  const double a = angle_deg * 0.017453292519943295;
  return {static_cast<float>(-std::cos(a)), static_cast<float>(-std::sin(a)), 0.0F, intensity};
}

}  // namespace hsim::airwake::test
