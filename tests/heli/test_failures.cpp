// An instructor's failures in the helicopter model (heli::Inputs::failed_engines,
// tail_rotor_drive_failed), from trim with the controls held, no AFCS.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "heli/trim.hpp"
#include "heli_test_support.hpp"

namespace hsim::heli {
namespace {

const Model& aw101_model() {
  static const Model m(test::aw101());
  return m;
}

struct Flight {
  std::vector<State> states;
  std::vector<Outputs> outputs;
  Status status = Status::ok;
};

// `seconds` from trim at `kt`, 914 m, controls at trim, the given failures from t = 0.
Flight fly(double kt, std::uint32_t failed_engines, bool tail_drive, double seconds) {
  TrimTarget t;
  t.speed_kt = kt;
  t.altitude_m = 914.4;
  const TrimResult r = trim(aw101_model(), t);
  EXPECT_TRUE(r.converged) << r.message;
  Flight run;
  State s = r.state;
  Inputs in;
  in.controls = r.controls;
  in.failed_engines = failed_engines;
  in.tail_rotor_drive_failed = tail_drive;
  const double dt = aw101_model().nominal_dt_s();
  const int n = static_cast<int>(std::ceil(seconds / dt));
  run.states.reserve(static_cast<std::size_t>(n) + 1);
  run.states.push_back(s);
  for (int i = 0; i < n; ++i) {
    in.env.altitude_m = -s.body.position_ned_m.z();
    Outputs o;
    run.status = aw101_model().step(s, in, dt, &o);
    if (run.status != Status::ok) break;
    run.states.push_back(s);
    run.outputs.push_back(o);
  }
  return run;
}

TEST(Failures, AFailedEngineRunsDownWithItsTimeConstantAndTheOthersShareTheDemand) {
  // AW101 file: three engines, 0.5 s torque time constant. Engine 1 fails at
  // 80 kt: its torque decays as exp(-t / 0.5 s) (the engine lag is first
  // order towards zero), engines 2 and 3 stay equal and take its share.
  const Params& p = aw101_model().params();
  ASSERT_EQ(p.engines.count, 3);
  const double tau = p.engines.time_constant_s;
  const Flight r = fly(80.0, 1U, false, 6.0);
  ASSERT_EQ(r.status, Status::ok) << to_string(r.status);
  const double dt = aw101_model().nominal_dt_s();
  const auto at = [&](double t_s) { return r.states[static_cast<std::size_t>(std::lround(t_s / dt))]; };
  const double q0 = r.states[0].rotor.engine_torque_Nm[0];
  ASSERT_GT(q0, 0.0);
  EXPECT_NEAR(at(tau).rotor.engine_torque_Nm[0] / q0, std::exp(-1.0), 0.01);
  EXPECT_NEAR(at(3 * tau).rotor.engine_torque_Nm[0] / q0, std::exp(-3.0), 0.01);
  const State& end = r.states.back();
  EXPECT_EQ(end.rotor.engine_torque_Nm[1], end.rotor.engine_torque_Nm[2]) << "the working engines share equally";
  const double total0 = r.states[0].rotor.engine_torque_Nm[0] + 2 * r.states[0].rotor.engine_torque_Nm[1];
  const double total1 = end.rotor.engine_torque_Nm[0] + 2 * end.rotor.engine_torque_Nm[1];
  std::printf(
      "one engine out at 80 kt: engines 2+3 %.0f -> %.0f kNm, total %.0f -> %.0f kNm, rotor %.2f -> %.2f rad/s\n",
      2 * r.states[0].rotor.engine_torque_Nm[1] / 1e3, 2 * end.rotor.engine_torque_Nm[1] / 1e3, total0 / 1e3,
      total1 / 1e3, r.states[0].rotor.speed_radps, end.rotor.speed_radps);
  EXPECT_GT(end.rotor.engine_torque_Nm[1], 1.4 * r.states[0].rotor.engine_torque_Nm[1]) << "they pick up the share";
  EXPECT_GT(end.rotor.speed_radps, 0.97 * p.main_rotor.omega_nominal_radps)
      << "two engines hold the rotor speed at 80 kt (the power bucket)";
}

TEST(Failures, WithAllEnginesOutTheRotorSpeedDecaysUnlessTheCollectiveGoesDown) {
  // Hover, collective held: nothing drives the rotor; its speed falls (the
  // pilot must lower the collective to autorotate).
  const Flight r = fly(0.0, 7U, false, 3.0);
  const double nominal = aw101_model().params().main_rotor.omega_nominal_radps;
  const State& end = r.states.back();
  std::printf("all engines out in hover: rotor %.2f -> %.2f rad/s in %.1f s\n", r.states[0].rotor.speed_radps,
              end.rotor.speed_radps, end.time_s - r.states[0].time_s);
  EXPECT_LT(end.rotor.speed_radps, 0.9 * nominal);
  for (double q : end.rotor.engine_torque_Nm) EXPECT_LT(q, 0.01 * r.states[0].rotor.engine_torque_Nm[0]);
}

TEST(Failures, ATailRotorDriveFailureLeavesTheMainRotorTorqueUnopposed) {
  // Hover, pedals held: no tail-rotor thrust; the fuselage yaws against the
  // main rotor's torque, the way the rotor turns (clockwise from above for
  // the AW101 file: the nose goes left, r < 0), faster than 10 deg/s within 2 s.
  const Flight r = fly(0.0, 0U, true, 2.0);
  ASSERT_FALSE(r.outputs.empty());
  EXPECT_EQ(r.outputs.back().tail_rotor_thrust_N, 0.0);
  EXPECT_EQ(r.outputs.back().tail_rotor_power_W, 0.0);
  const double yaw_rate = r.states.back().body.omega_body_radps.z();
  std::printf("tail-rotor drive failure in hover: yaw rate %.1f deg/s after 2 s\n", yaw_rate * 180.0 / M_PI);
  // The reaction turns the fuselage the way the rotor turns: r has the sign
  // of `rotation` (+1 counter-clockwise from above: nose right).
  const double sense = aw101_model().params().main_rotor.rotation;
  EXPECT_GT(sense * yaw_rate, 10.0 * M_PI / 180.0);
}

}  // namespace
}  // namespace hsim::heli
