#pragma once
// NACA 0012 section lift and drag over the full -180..+180 deg range of
// angle of attack (attached flow, stall, flat-plate region, reverse flow).
// The anchors and their sources are in src/airfoil.cpp; the lookup is inline
// here because the rotor calls it for every blade element of every stage.
#include <array>
#include <cmath>
#include <cstddef>
#include <numbers>

namespace hsim::heli {

struct SectionCoefficients {
  double lift = 0.0;
  double drag = 0.0;
};

namespace detail {
// Uniform 0.5 deg table over 0..180 deg, linear between the published anchors.
struct Naca0012Table {
  static constexpr int kSteps = 360;
  static constexpr double kStepDeg = 180.0 / kSteps;
  std::array<double, kSteps + 1> cl{};
  std::array<double, kSteps + 1> cd{};
};
extern const Naca0012Table kNaca0012;
}  // namespace detail

// alpha in radians, any value (wrapped to (-pi, pi]). C_l is odd and C_d even in alpha.
#if defined(__GNUC__)
[[gnu::always_inline]]
#endif
inline SectionCoefficients
naca0012(double alpha_rad) noexcept {
  using T = detail::Naca0012Table;
  constexpr double kPi = std::numbers::pi;
  double a = alpha_rad;
  if (a > kPi || a < -kPi) a = std::remainder(a, 2.0 * kPi);  // to [-pi, pi]
  const double sign = a < 0.0 ? -1.0 : 1.0;
  a = std::fabs(a) * (180.0 / kPi / T::kStepDeg);
  if (!(a >= 0.0)) a = 0.0;  // NaN guard: keep the index valid
  if (a > T::kSteps) a = T::kSteps;
  int i = static_cast<int>(a);
  if (i >= T::kSteps) i = T::kSteps - 1;
  const double f = a - i;
  const auto k = static_cast<std::size_t>(i);
  const T& t = detail::kNaca0012;
  SectionCoefficients c;
  c.lift = sign * (t.cl[k] + f * (t.cl[k + 1] - t.cl[k]));
  c.drag = t.cd[k] + f * (t.cd[k + 1] - t.cd[k]);
  return c;
}

}  // namespace hsim::heli
