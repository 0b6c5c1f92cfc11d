#include <gtest/gtest.h>

#include <cmath>

#include "atmosphere/isa.hpp"
#include "heli/airfoil.hpp"

namespace {
constexpr double kDeg = 3.14159265358979323846 / 180.0;
}

TEST(Isa, SeaLevelAndTropopause) {
  // ISO 2533:1975 table values.
  const auto sl = hsim::atmosphere::isa(0.0);
  EXPECT_NEAR(sl.density_kgpm3, 1.2250, 1e-4);
  EXPECT_NEAR(sl.speed_of_sound_mps, 340.294, 1e-2);
  const auto t11 = hsim::atmosphere::isa(11000.0);
  EXPECT_NEAR(t11.temperature_K, 216.65, 1e-6);
  EXPECT_NEAR(t11.pressure_Pa, 22632.0, 2.0);  // 22,632.06 Pa
  EXPECT_NEAR(t11.density_kgpm3, 0.36392, 1e-4);
  const auto f3000 = hsim::atmosphere::isa(914.4);  // 3,000 ft: 1.1209 kg/m^3
  EXPECT_NEAR(f3000.density_kgpm3, 1.1209, 5e-4);
}

TEST(Naca0012, SymmetryAndWrapping) {
  using hsim::heli::naca0012;
  for (double a = -180.0; a <= 180.0; a += 7.5) {
    EXPECT_NEAR(naca0012(a * kDeg).lift, -naca0012(-a * kDeg).lift, 1e-12) << a;  // odd
    EXPECT_NEAR(naca0012(a * kDeg).drag, naca0012(-a * kDeg).drag, 1e-12) << a;   // even
  }
  EXPECT_NEAR(naca0012(370.0 * kDeg).lift, naca0012(10.0 * kDeg).lift, 1e-9);
  EXPECT_NEAR(naca0012(-350.0 * kDeg).drag, naca0012(10.0 * kDeg).drag, 1e-9);
}

// Attached flow and stall against the published tables the section data cite
// (src/airfoil.cpp). The table is resampled on a 0.5 deg grid, so values at
// the sources' own angles come back within the interpolation error stated.
TEST(Naca0012, AttachedFlowAndStallMatchPublishedData) {
  using hsim::heli::naca0012;
  // Ladson 1988, NASA TM-4074, Re 6e6, M 0.15, 80 grit: C_l 0.4316 at
  // 4.04 deg, 0.8873 at 8.30 deg, 1.2605 at 12.12 deg (within 0.005: the
  // 0.5 deg grid on a straight lift curve).
  EXPECT_NEAR(naca0012(4.04 * kDeg).lift, 0.4316, 0.005);
  EXPECT_NEAR(naca0012(8.30 * kDeg).lift, 0.8873, 0.005);
  EXPECT_NEAR(naca0012(12.12 * kDeg).lift, 1.2605, 0.005);
  // Lift slope 0.107 per deg over 0-8 deg (Ladson: 0.8873 / 8.30); Abbott &
  // von Doenhoff 1959 give about 0.11 per deg. Within 3 %.
  const double slope = (naca0012(8.0 * kDeg).lift - naca0012(0.0).lift) / 8.0;
  EXPECT_NEAR(slope, 0.107, 0.107 * 0.03);
  // C_l,max: Ladson 1.6116 at 17.13 deg (Abbott & von Doenhoff: about 1.6 at
  // 16.4 deg). The 0.5 deg grid puts the peak at 17.0 deg; within 0.01 and
  // 0.5 deg.
  double best = 0.0, at = 0.0;
  for (double a = 0.0; a <= 30.0; a += 0.05) {
    if (naca0012(a * kDeg).lift > best) best = naca0012(a * kDeg).lift, at = a;
  }
  EXPECT_NEAR(best, 1.6116, 0.01);
  EXPECT_NEAR(at, 17.13, 0.5);
  // Stall: Ladson C_l 0.9967, C_d 0.1879 at 18.02 deg (within the grid error
  // of the steep post-stall segment, 0.05 and 0.01).
  EXPECT_NEAR(naca0012(18.0 * kDeg).lift, 0.9967, 0.05);
  EXPECT_NEAR(naca0012(18.0 * kDeg).drag, 0.1879, 0.01);
  // Drag, Sheldahl & Klimas 1981, SAND80-2114, Re 5e6: 0.0064 at 0 deg (the
  // usual C_d0 of 0.006-0.008 for a smooth 12 % section), 0.0092 at 8 deg,
  // 0.0130 at 12 deg, 0.0198 at 16 deg (table angles: exact to 1e-9).
  EXPECT_NEAR(naca0012(0.0).drag, 0.0064, 1e-9);
  EXPECT_NEAR(naca0012(8.0 * kDeg).drag, 0.0092, 1e-9);
  EXPECT_NEAR(naca0012(12.0 * kDeg).drag, 0.0130, 1e-9);
  EXPECT_NEAR(naca0012(16.0 * kDeg).drag, 0.0198, 1e-9);
}

// Beyond 20 deg the table follows the shape of SAND80-2114 (reconstructed,
// see src/airfoil.cpp): these are shape checks, not checks against numbers.
TEST(Naca0012, PostStallAndReverseFlowShape) {
  using hsim::heli::naca0012;
  // Flat plate at 90 deg: C_d about 2, no lift.
  EXPECT_NEAR(naca0012(90.0 * kDeg).drag, 2.0, 0.1);
  EXPECT_NEAR(naca0012(90.0 * kDeg).lift, 0.0, 1e-9);
  // Reverse flow (180 deg) is a low-drag attitude.
  EXPECT_LT(naca0012(180.0 * kDeg).drag, 0.05);
  // Near reverse flow with positive pitch the lift is negative (airfoil at -5 deg, sharp edge first).
  EXPECT_LT(naca0012(175.0 * kDeg).lift, 0.0);
  // The drag rises monotonically from 0 to 90 deg.
  for (double a = 0.0; a < 90.0; a += 0.5) EXPECT_LE(naca0012(a * kDeg).drag, naca0012((a + 0.5) * kDeg).drag) << a;
}
