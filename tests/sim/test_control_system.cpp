// The control system in the loop (tasks::DynamicsTask with
// SimSetup::control_system): its delays are exact whole ticks between the
// cockpit, the AFCS mix and the blades; the AW101 file's actuators fly the
// automatic pilot's approach; what saturates is counted.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "config/control_system_config.hpp"
#include "sim_test_support.hpp"
#include "tasks/simulation.hpp"

namespace hsim {
namespace {

control_system::ControlSystemParams aw101_control_system(const tasks::SimSetup& s) {
  config::Document doc(s.scenario.resolve(s.scenario.aircraft_file));
  const auto spec = config::read_control_system(doc, s.aircraft.rigging);
  EXPECT_TRUE(spec.has_value()) << "the AW101 file has a [control_system]";
  return spec ? spec->at_step(s.dt_s) : control_system::ControlSystemParams{};
}

TEST(ControlSystemInTheLoop, DelaysAreExactTicksFromCockpitToMixAndFromMixToBlades) {
  // SAS off (the mix is then the stick plus a constant trim) and servos so
  // fast they settle within a step: what the AFCS mixes is the automatic
  // pilot's stick 5 ticks late, and what the blades get is the rigging's
  // angles of that mix 7 ticks late.
  tasks::SimSetup setup = test::default_setup();
  setup.afcs_modes = afcs::ModeRequest{};
  setup.afcs_modes.sas = false;
  control_system::ControlSystemParams cs = aw101_control_system(setup);
  cs.inceptor_delay_ticks = 5;
  cs.actuator_delay_ticks = 7;
  for (auto* a : {&cs.main_actuators[0], &cs.main_actuators[1], &cs.main_actuators[2], &cs.tail_actuator}) {
    a->natural_frequency_radps = 2.0e4;
    a->damping_ratio = 1.0;
    a->rate_limit_per_s = std::numeric_limits<double>::infinity();
  }
  setup.control_system = cs;
  tasks::Simulation sim(setup);
  test::Hooked h(sim, [](std::uint64_t) {});
  test::run_schedule(sim, 3000, &h);
  const auto& st = h.states;
  ASSERT_EQ(st.size(), 3000u);
  double stick_moved = 0.0, worst_mix = 0.0, worst_blade = 0.0;
  for (std::size_t k = 20; k < st.size(); ++k) {
    for (std::size_t a = 0; a < 4; ++a) {
      stick_moved = std::max(stick_moved, std::abs(st[k].pilot_stick[a] - st[k - 1].pilot_stick[a]));
      // controls = stick 5 ticks ago + the (constant) parallel trim.
      worst_mix = std::max(worst_mix, std::abs((st[k].controls[a] - st[k - 5].pilot_stick[a]) -
                                               (st[k - 1].controls[a] - st[k - 6].pilot_stick[a])));
    }
    const std::array<double, 4>& c = st[k - 7].controls;
    const heli::BladeAngles want = heli::blade_angles(setup.aircraft.rigging, {c[0], c[1], c[2], c[3]});
    const std::array<double, 4> w{want.theta0_rad, want.theta1c_rad, want.theta1s_rad, want.tail_collective_rad};
    for (std::size_t i = 0; i < 4; ++i) worst_blade = std::max(worst_blade, std::abs(st[k].blade_angles_rad[i] - w[i]));
  }
  EXPECT_GT(stick_moved, 1e-4) << "the automatic pilot moves the stick, so the delays are seen";
  EXPECT_LT(worst_mix, 1e-12) << "the mix is the cockpit's stick 5 ticks late";
  EXPECT_LT(worst_blade, 1e-9) << "the blades get the mix 7 ticks late (rad)";
  // A one-tick error would show: the stick's largest step is far above both bounds.
  EXPECT_EQ(st.back().actuator_rate_limited_steps[0], 0u);
}

TEST(ControlSystemInTheLoop, TheAw101ServosStartAtRestAndPassThePilotsStepsAtTheirRate) {
  // The file's own control system. At the first step the blades are where
  // the rigging puts them (the servos start at rest there). The automatic
  // pilot's first command lowers the collective by about 5 deg in one step;
  // the blades follow it no faster than the three servos' rate limit lets
  // the plate fall (0.25 m/s of ram at 4 rad of pitch per metre: 1 rad/s,
  // against the rigging's 36 rad/s),
  // the rate-limited steps are counted, and the blades then settle on the
  // rigging's angles.
  tasks::SimSetup setup = test::default_setup();
  setup.control_system = aw101_control_system(setup);
  const control_system::ControlSystemParams& cs = *setup.control_system;
  tasks::Simulation sim(setup);
  test::Hooked h(sim, [](std::uint64_t) {});
  test::run_schedule(sim, 4000, &h);
  const auto& st = h.states;
  const auto rigging = [&](const tasks::SimState& s) {
    const heli::BladeAngles b =
        heli::blade_angles(setup.aircraft.rigging, {s.controls[0], s.controls[1], s.controls[2], s.controls[3]});
    return std::array<double, 4>{b.theta0_rad, b.theta1c_rad, b.theta1s_rad, b.tail_collective_rad};
  };
  const auto first = rigging(st[0]);
  for (std::size_t i = 0; i < 4; ++i) EXPECT_NEAR(st[0].blade_angles_rad[i], first[i], 1e-12) << i;
  const double max_theta0_rate = cs.main_actuators[0].rate_limit_per_s * cs.swashplate.pitch_per_m_radpm;
  double rig_step = 0.0, blade_rate = 0.0;
  for (std::size_t k = 1; k < st.size(); ++k) {
    rig_step = std::max(rig_step, std::abs(rigging(st[k])[0] - rigging(st[k - 1])[0]));
    const double rate = std::abs(st[k].blade_angles_rad[0] - st[k - 1].blade_angles_rad[0]) / setup.dt_s;
    blade_rate = std::max(blade_rate, rate);
  }
  EXPECT_GT(rig_step, 0.05) << "the pilot's first collective command is a step (rad)";
  EXPECT_LE(blade_rate, max_theta0_rate * (1.0 + 1e-9)) << "rad/s";
  // theta0 is k times the mean of the three rams (120 deg apart); the
  // cyclic holds them apart, so not all three bind on the same step.
  EXPECT_GT(blade_rate, 0.5 * max_theta0_rate) << "a ramp near the limit, where the rigging jumped";
  std::uint64_t limited = 0;
  for (std::size_t i = 0; i < 3; ++i) limited += st.back().actuator_rate_limited_steps[i];
  EXPECT_GT(limited, 0u);
  // Settled by the end: the blades within 0.2 deg of the rigging's angles.
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_NEAR(st.back().blade_angles_rad[i], rigging(st.back())[i], 0.0035) << i;
  }
}

}  // namespace
}  // namespace hsim
