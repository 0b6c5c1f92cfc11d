#include <gtest/gtest.h>

#include "config/executive_config.hpp"

TEST(ExecutiveConfig, RotorTickIsTwoPointSixMilliseconds) {
  // dt = 2 pi / (110 * 21.98) = 2.598720 ms (seed paper eq. 1: "about 2.6e-3 s").
  EXPECT_EQ(hsim::config::rotor_tick_ns(110, 21.98), 2'598'720);
}

TEST(ExecutiveConfig, DefaultFilesLoad) {
  const auto cfg = hsim::config::load_executive_config(hsim::config::default_executive_path(),
                                                       hsim::config::default_aircraft_path());
  EXPECT_EQ(cfg.n_dt, 110);
  EXPECT_DOUBLE_EQ(cfg.omega_nominal_radps, 21.98);
  EXPECT_NEAR(static_cast<double>(cfg.tick_ns()) * 1e-6, 2.600, 0.0015);
}
