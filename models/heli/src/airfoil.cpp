// NACA 0012 lift and drag coefficients through 180 deg.
//
// Attached flow and stall, 0-19 deg, are published numbers:
//  [L] C. L. Ladson, "Effects of independent variation of Mach and Reynolds
//      numbers on the low-speed aerodynamic characteristics of the NACA 0012
//      airfoil section", NASA TM-4074, 1988: Re = 6 x 10^6, M = 0.15,
//      transition fixed with 80-grit; the lift column, and the drag through
//      and beyond stall (17.13-19.08 deg). As tabulated on the NASA Langley
//      Turbulence Modeling Resource, NACA 0012 validation case
//      (turbmodels.larc.nasa.gov/naca0012_val.html). Lift slope
//      0.4316 / 4.04 = 0.107 per deg, C_l,max 1.61 at 17.1 deg, stall to
//      C_l 1.00 at 18.0 deg. Abbott & von Doenhoff (1959), Theory of Wing
//      Sections, appendix IV, NACA 0012 at Re = 6 x 10^6, agree: C_l,max
//      about 1.6 near 16.4 deg, slope about 0.11 per deg.
//  [S] R. E. Sheldahl and P. C. Klimas, "Aerodynamic characteristics of seven
//      symmetrical airfoil sections through 180-degree angle of attack for
//      use in aerodynamic analysis of vertical axis wind turbines", Sandia
//      SAND80-2114, 1981, NACA 0012 drag at Re = 5 x 10^6 (the smooth
//      section; as re-issued with corrections by L. Lazauskas): C_d 0.0064 at
//      0 deg rising to 0.0198 at 16 deg; the drag column 0-16 deg. Roughness
//      and compressibility come on top through main_rotor.drag_increment.
// Above 20 deg (the post-stall plateau, C_d about 2 at 90 deg, and the
// reverse-flow region near 180 deg, where the section acts as an airfoil with
// a sharp leading edge) the values are a reconstruction that follows the
// shape of the SAND80-2114 tables [R], not a transcription; they matter only
// in reverse flow and on the tail surfaces at large incidence, and should be
// replaced by the report's values where a study depends on them. Between
// anchors the curves are linear. C_l is odd and C_d even in alpha.
#include "heli/airfoil.hpp"

#include <cstddef>

namespace hsim::heli {
namespace {

struct Anchor {
  double alpha_deg, value;
};

// Lift: [L] to 19.08 deg, [R] beyond.
constexpr Anchor kLift[] = {
    {0.0, 0.0},      {2.05, 0.2125},  {4.04, 0.4316},  {6.09, 0.6546},  {8.30, 0.8873},  {10.12, 1.0707},
    {11.13, 1.1685}, {12.12, 1.2605}, {13.08, 1.3455}, {14.22, 1.4365}, {15.26, 1.5129}, {16.30, 1.5739},
    {17.13, 1.6116}, {18.02, 0.9967}, {19.08, 1.1358}, {20, 1.05},      {25, 0.850},     {30, 0.880},
    {35, 0.940},     {40, 0.980},     {45, 1.000},     {50, 0.960},     {55, 0.890},     {60, 0.800},
    {70, 0.560},     {80, 0.300},     {90, 0.000},     {100, -0.300},   {110, -0.550},   {120, -0.730},
    {130, -0.820},   {140, -0.830},   {150, -0.740},   {155, -0.650},   {160, -0.620},   {165, -0.720},
    {170, -0.700},   {175, -0.420},   {180, 0.000},
};

// Drag: [S] 0-16 deg, [L] 17.13-19.08 deg, [R] beyond.
constexpr Anchor kDrag[] = {
    {0, 0.0064},   {1, 0.0064},   {2, 0.0066},   {3, 0.0068},     {4, 0.0072},     {5, 0.0076},     {6, 0.0081},
    {7, 0.0086},   {8, 0.0092},   {9, 0.0098},   {10, 0.0106},    {11, 0.0118},    {12, 0.0130},    {13, 0.0143},
    {14, 0.0159},  {15, 0.0177},  {16, 0.0198},  {17.13, 0.0256}, {18.02, 0.1879}, {19.08, 0.2729}, {20, 0.2900},
    {25, 0.3700},  {30, 0.5000},  {35, 0.6500},  {40, 0.8200},    {45, 1.0000},    {50, 1.1700},    {55, 1.3300},
    {60, 1.4800},  {70, 1.7400},  {80, 1.9100},  {90, 1.9800},    {100, 1.9100},   {110, 1.7400},   {120, 1.4800},
    {130, 1.1700}, {140, 0.8800}, {150, 0.5800}, {155, 0.4200},   {160, 0.2900},   {165, 0.1600},   {170, 0.0800},
    {175, 0.0350}, {180, 0.0250},
};

template <std::size_t N>
constexpr double interpolate(const Anchor (&a)[N], double alpha_deg) {
  std::size_t j = 0;
  while (j + 2 < N && a[j + 1].alpha_deg < alpha_deg) ++j;
  double f = (alpha_deg - a[j].alpha_deg) / (a[j + 1].alpha_deg - a[j].alpha_deg);
  f = f < 0.0 ? 0.0 : (f > 1.0 ? 1.0 : f);
  return a[j].value + f * (a[j + 1].value - a[j].value);
}

constexpr detail::Naca0012Table build() {
  detail::Naca0012Table t;
  for (int i = 0; i <= detail::Naca0012Table::kSteps; ++i) {
    const double a = i * detail::Naca0012Table::kStepDeg;
    t.cl[static_cast<std::size_t>(i)] = interpolate(kLift, a);
    t.cd[static_cast<std::size_t>(i)] = interpolate(kDrag, a);
  }
  return t;
}

constexpr detail::Naca0012Table kBuilt = build();
static_assert(kBuilt.cl[0] == 0.0 && kBuilt.cl[detail::Naca0012Table::kSteps] == 0.0);

}  // namespace

// The uniform table the inline lookup in airfoil.hpp reads, built at compile time from the anchors.
constinit const detail::Naca0012Table detail::kNaca0012 = kBuilt;

}  // namespace hsim::heli
