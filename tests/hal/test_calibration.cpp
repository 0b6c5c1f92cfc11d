#include <gtest/gtest.h>

#include "hal/inceptors/inceptor_calibration.hpp"

namespace hsim::hal {
namespace {

TEST(Calibration, PiecewiseLinearAroundAnOffCentreNeutral) {
  Calibration c;
  c.min = 0;
  c.centre = 600;  // a stick whose neutral is not mid-range
  c.max = 1000;
  c.from_device = false;
  EXPECT_DOUBLE_EQ(c.apply(0), -1.0);
  EXPECT_DOUBLE_EQ(c.apply(600), 0.0);
  EXPECT_DOUBLE_EQ(c.apply(1000), 1.0);
  EXPECT_DOUBLE_EQ(c.apply(300), -0.5);
  EXPECT_DOUBLE_EQ(c.apply(800), 0.5);
  EXPECT_DOUBLE_EQ(c.apply(-50), -1.0);  // clamped
  EXPECT_DOUBLE_EQ(c.apply(2000), 1.0);
}

TEST(Calibration, DeadBandIsContinuous) {
  Calibration c;
  c.deadband = 0.1;
  EXPECT_DOUBLE_EQ(c.apply(0.05), 0.0);
  EXPECT_DOUBLE_EQ(c.apply(-0.1), 0.0);
  EXPECT_NEAR(c.apply(0.1 + 1e-9), 0.0, 1e-8);  // no jump at the edge
  EXPECT_DOUBLE_EQ(c.apply(1.0), 1.0);          // full deflection still reaches 1
  EXPECT_DOUBLE_EQ(c.apply(0.55), 0.5);         // (0.55 - 0.1) / 0.9
}

TEST(Calibration, CurveAndInversion) {
  Calibration c;
  c.curve = 0.5;  // y = 0.5 x + 0.5 x^3
  EXPECT_DOUBLE_EQ(c.apply(0.5), 0.25 + 0.0625);
  EXPECT_DOUBLE_EQ(c.apply(1.0), 1.0);
  EXPECT_DOUBLE_EQ(c.apply(-1.0), -1.0);
  c.invert = true;
  EXPECT_DOUBLE_EQ(c.apply(0.5), -(0.25 + 0.0625));
}

TEST(Calibration, UnipolarCollective) {
  Calibration c;
  c.centred = false;
  c.min = 100;
  c.max = 900;
  EXPECT_DOUBLE_EQ(c.apply(100), 0.0);
  EXPECT_DOUBLE_EQ(c.apply(500), 0.5);
  EXPECT_DOUBLE_EQ(c.apply(900), 1.0);
  EXPECT_DOUBLE_EQ(c.apply(0), 0.0);
  c.invert = true;
  EXPECT_DOUBLE_EQ(c.apply(300), 0.75);
}

TEST(Calibration, Check) {
  Calibration c;
  EXPECT_EQ(c.check(), "");
  c.centre = 2.0;
  EXPECT_NE(c.check(), "");
  c = Calibration{};
  c.deadband = 0.6;
  EXPECT_NE(c.check(), "");
  c = Calibration{};
  c.centred = false;
  c.min = 5;
  c.max = 5;
  EXPECT_NE(c.check(), "");
}

}  // namespace
}  // namespace hsim::hal
