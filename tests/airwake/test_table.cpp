// The airwake table: what it gives at and between its points, at and
// between its angles, outside its box and beyond its angles, and what it
// refuses.
#include <gtest/gtest.h>

#include <cmath>

#include "airwake_test_support.hpp"

namespace hsim::airwake {
namespace {

constexpr double kDeg = 0.017453292519943295;

// A field linear in x, y, z (trilinear interpolation reproduces it exactly).
Cell linear(double angle_deg, double x, double y, double z) {
  Cell c = test::free_cell(angle_deg);
  c.u += static_cast<float>(0.01 * (x + 40.0));
  c.v += static_cast<float>(0.02 * y);
  c.w += static_cast<float>(-0.005 * (z + 10.0));
  c.intensity = static_cast<float>(0.1 + 0.002 * (x + 60.0));
  return c;
}

TEST(AirwakeTable, GivesItsValuesAtItsPointsAndInterpolatesBetweenThem) {
  const Table t(test::make_table({0.0}, false, linear));
  for (const Vec3& p : {Vec3(-60, -10, -20), Vec3(-40, 4, -8), Vec3(-20, 10, -4)}) {
    const Cell want = linear(0.0, p.x(), p.y(), p.z());
    const Cell got = t.normalised(0.0, p);
    EXPECT_NEAR(got.u, want.u, 1e-6) << p.transpose();
    EXPECT_NEAR(got.v, want.v, 1e-6);
    EXPECT_NEAR(got.w, want.w, 1e-6);
    EXPECT_NEAR(got.intensity, want.intensity, 1e-6);
  }
  // Between nodes: a linear field is reproduced exactly.
  const Vec3 p(-41.3, 3.7, -13.1);
  const Cell want = linear(0.0, p.x(), p.y(), p.z());
  const Cell got = t.normalised(0.0, p);
  EXPECT_NEAR(got.u, want.u, 1e-6);
  EXPECT_NEAR(got.v, want.v, 1e-6);
  EXPECT_NEAR(got.w, want.w, 1e-6);
  EXPECT_NEAR(got.intensity, want.intensity, 1e-6);
}

TEST(AirwakeTable, OutsideItsBoxTheWakeFadesIntoTheFreeStreamNeverExtrapolated) {
  TableData d = test::make_table({0.0}, false, linear);
  d.free_intensity = 0.03;
  d.edge_blend_m = 10.0;
  const Table t(d);
  const Table::AtAngle a = t.at_angle(0.0);
  // At the box's face: the table's value.
  const Sample face = t.sample(a, Vec3(-20.0, 0.0, -10.0));
  EXPECT_DOUBLE_EQ(face.wake_weight, 1.0);
  EXPECT_NEAR(face.velocity_perturbation.x(), 0.2, 1e-6);
  // 4 m beyond it: the face's value, 60 % of the way from the free stream.
  const Sample near = t.sample(a, Vec3(-16.0, 0.0, -10.0));
  EXPECT_NEAR(near.wake_weight, 0.6, 1e-12);
  EXPECT_NEAR(near.velocity_perturbation.x(), 0.6 * 0.2, 1e-6);
  EXPECT_NEAR(near.intensity, 0.03 + 0.6 * (linear(0, -20, 0, -10).intensity - 0.03), 1e-6);
  // 10 m beyond it and further: the free stream exactly.
  for (const Vec3& p : {Vec3(-10.0, 0.0, -10.0), Vec3(200.0, 50.0, -500.0), Vec3(-1e6, 0.0, 0.0)}) {
    const Sample s = t.sample(a, p);
    EXPECT_EQ(s.velocity_perturbation, Vec3::Zero()) << p.transpose();
    EXPECT_EQ(s.intensity, 0.03);
    EXPECT_EQ(s.wake_weight, 0.0);
  }
}

TEST(AirwakeTable, AnglesAreInterpolatedAndBeyondTheLastTheWakeFadesOut) {
  // Each angle's table: free stream plus a downwash of angle/100 everywhere.
  const auto f = [](double a, double, double, double) {
    Cell c = test::free_cell(a);
    c.w = static_cast<float>(a / 100.0);
    return c;
  };
  TableData d = test::make_table({0.0, 15.0, 30.0}, false, f);
  d.angle_fade_deg = 15.0;
  const Table t(d);
  const Vec3 p(-40, 0, -10);
  EXPECT_NEAR(t.normalised(15.0 * kDeg, p).w, 0.15, 1e-6);
  EXPECT_NEAR(t.normalised(20.0 * kDeg, p).w, 0.20, 1e-6);
  // The free stream at the angle asked, not the slices' mix.
  const Cell c = t.normalised(20.0 * kDeg, p);
  EXPECT_NEAR(c.u, -std::cos(20.0 * kDeg), 1e-6);
  EXPECT_NEAR(c.v, -std::sin(20.0 * kDeg), 1e-6);
  // Beyond 30 deg: the 30 deg wake, fading to nothing at 45 deg.
  EXPECT_NEAR(t.normalised(37.5 * kDeg, p).w, 0.5 * 0.30, 1e-6);
  EXPECT_EQ(t.normalised(45.0 * kDeg, p).w, 0.0F);
  EXPECT_EQ(t.normalised(180.0 * kDeg, p).w, 0.0F);
  // Below the first angle (a table that starts at 0 and is not mirrored).
  EXPECT_NEAR(t.normalised(-7.5 * kDeg, p).w, 0.0, 1e-6);  // the 0 deg wake is none
}

TEST(AirwakeTable, AMirroredTableGivesThePortWindAsTheStarboardWindsMirrorImage) {
  // At 30 deg from starboard: a sidewash to port on the starboard side only.
  const auto f = [](double a, double, double y, double) {
    Cell c = test::free_cell(a);
    if (a > 0.0 && y > 0.0) c.v -= static_cast<float>(0.01 * y);
    return c;
  };
  const Table t(test::make_table({0.0, 30.0}, true, f));
  const Cell green = t.normalised(30.0 * kDeg, Vec3(-40, 6, -10));
  const Cell red = t.normalised(-30.0 * kDeg, Vec3(-40, -6, -10));
  EXPECT_NEAR(green.v, -std::sin(30.0 * kDeg) - 0.06, 1e-6);
  EXPECT_NEAR(red.v, -green.v, 1e-6);
  EXPECT_NEAR(red.u, green.u, 1e-6);
  EXPECT_NEAR(t.normalised(-30.0 * kDeg, Vec3(-40, 6, -10)).v, std::sin(30.0 * kDeg), 1e-6);
}

TEST(AirwakeTable, AUniformTableLeavesTheFreeStreamToRounding) {
  const Table t(
      test::make_table({0.0, 15.0, 30.0}, true, [](double a, double, double, double) { return test::free_cell(a); }));
  for (double a : {-30.0, -7.0, 0.0, 10.0, 22.0, 30.0}) {
    for (const Vec3& p : {Vec3(-40, 0, -10), Vec3(-21.1, -9.3, -5.2)}) {
      const Sample s = t.sample(t.at_angle(a * kDeg), p);
      EXPECT_LT(s.velocity_perturbation.norm(), 1e-7) << a;
    }
  }
}

TEST(AirwakeTable, MalformedTablesAreRefusedWithWhatIsWrong) {
  const auto ok = [] { return test::make_table({0.0, 30.0}, false, linear); };
  const auto refused = [](const TableData& d) {
    const auto e = validate(d);
    return e ? *e : std::string("(accepted)");
  };
  EXPECT_EQ(validate(ok()), std::nullopt);
  TableData d = ok();
  d.cells[17].w = std::nanf("");
  EXPECT_EQ(refused(d), "cells[17]: not finite");
  d = ok();
  d.cells.pop_back();
  EXPECT_NE(refused(d).find("cells: 4157 given, the grid has 4158"), std::string::npos) << refused(d);
  d = ok();
  d.angles_deg = {30.0, 0.0};
  EXPECT_EQ(refused(d), "angles[1]: must increase (0.000000 after 30.000000)");
  d = ok();
  d.x.step = -2.0;
  EXPECT_NE(refused(d).find("x: spacing must be > 0"), std::string::npos);
  d = ok();
  d.y.count = 1;
  EXPECT_NE(refused(d).find("y: needs at least 2 points"), std::string::npos);
  d = ok();
  d.cells[3].intensity = -0.1F;
  EXPECT_EQ(refused(d), "cells[3]: intensity must be >= 0");
  d = ok();
  d.mirror = true;
  d.angles_deg = {10.0, 30.0};
  EXPECT_NE(refused(d).find("mirror"), std::string::npos);
  EXPECT_THROW(Table{d}, std::invalid_argument);
}

}  // namespace
}  // namespace hsim::airwake
