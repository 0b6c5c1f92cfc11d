// The flight step without the executive (flight/flight_step.hpp): its stages
// called by hand, tick by tick, from a trimmed 60 kt start 1 km from the
// ship, as the dynamics task calls them; and the instructor's component.
#include <gtest/gtest.h>

#include <cmath>

#include "afcs/afcs.hpp"
#include "config/aircraft_config.hpp"
#include "config/contact_config.hpp"
#include "config/scenario_config.hpp"
#include "config/ship_config.hpp"
#include "flight/flight_step.hpp"
#include "heli/trim.hpp"
#include "mission/ship_relative.hpp"

namespace hsim::flight {
namespace {

constexpr double kDt = 0.0026;

struct Rig {
  config::ScenarioConfig scenario = config::load_scenario(config::default_scenario_path());
  heli::Params aircraft;
  std::vector<contact::LegParams> gear;
  ship::Params ship_params;
  ship::SeaParams sea;
  afcs::Params afcs;
  std::optional<heli::Model> heli;
  std::optional<contact::ContactModel> contact;
  std::optional<ship::ShipModel> ship;
  std::optional<FlightParams> params;
  heli::TrimResult trim;
  pilot::Trim pilot_trim;

  Rig() {
    config::Document doc(scenario.resolve(scenario.aircraft_file));
    aircraft = config::read_aircraft(doc);
    gear = config::read_landing_gear(doc.root());
    ship_params = config::load_ship(scenario.resolve(scenario.ship_file));
    EXPECT_TRUE(ship::SeaParams::from_sea_state(5, sea));
    heli.emplace(aircraft);
    contact.emplace(gear);
    ship.emplace(ship_params, ship::Sea(sea));
    ship->reset(0.0, 0.0, 0.0, 0.0);
    heli::TrimTarget target;
    target.speed_kt = 60.0;
    target.altitude_m = 100.0;
    trim = heli::trim(*heli, target);
    EXPECT_TRUE(trim.converged) << trim.message;
    trim.state.body.position_ned_m = {-1000.0, 0.0, -100.0};
    pilot_trim.stick = {trim.pilot.long_cyclic, trim.pilot.lat_cyclic, trim.pilot.collective, trim.pilot.pedal};
    params.emplace(aircraft, ship_params, afcs, gear);
    params->judge = {scenario.on_deck_hold_s, scenario.duration_s};
    params->dt_s = kDt;
  }
  FlightStep step() { return FlightStep(*params, {*heli, *contact, *ship}, trim.state, pilot_trim); }
  PilotOut pilot(std::uint64_t seq) const {
    PilotOut po;
    po.seq = seq;
    po.stick = pilot_trim.stick;
    return po;
  }
};

TEST(FlightStep, ItsStagesFlyTheAutomaticPilotsStickThroughTheMixAndAssembleTheState) {
  Rig rig;
  FlightStep f = rig.step();
  PilotOut po = rig.pilot(7);
  po.stick[0] += 0.01;
  AfcsOut ao;
  ao.series = {0.002, 0.0, 0.0, 0.0};
  const SelectionOut c = f.select_controls(0, kDt, po, nullptr);
  EXPECT_EQ(c.stick, po.stick);
  EXPECT_FALSE(c.human_in_control);
  EXPECT_FALSE(f.flown_from_cockpit());
  const FlightStep::Result& r = f.advance(ao);
  const SimState& s = r.state;
  EXPECT_EQ(s.tick, 0u);
  EXPECT_DOUBLE_EQ(s.t_s, kDt);
  EXPECT_EQ(s.inceptor_seq, 7u);
  afcs::PilotInput pin;
  pin.stick = po.stick;
  EXPECT_EQ(s.controls, afcs::mix(rig.afcs, pin, ao.trim, ao.series));
  EXPECT_EQ(s.afcs_series, ao.series);
  EXPECT_NEAR(s.pos_ned_m[0], -1000.0 + 30.9 * kDt, 0.05) << "60 kt north";
  EXPECT_EQ(s.legs_on_deck, 0);
  ASSERT_NE(r.mission, nullptr);
  EXPECT_EQ(r.mission->result, MissionResult::kInProgress);
  // The state's timestamps are the caller's.
  EXPECT_EQ(s.t_publish_ns, 0);
  EXPECT_EQ(s.step_cpu_ns, 0);
}

TEST(FlightStep, ASampleIsCountedFromTheFirstTickThatReadIt) {
  Rig rig;
  FlightStep f = rig.step();
  for (std::uint64_t k = 0; k < 8; ++k) {
    f.select_controls(k, kDt, rig.pilot(1 + k / 4), nullptr);  // a new command every 4 ticks
    const SimState& s = f.advance(AfcsOut{}).state;
    EXPECT_EQ(s.inceptor_seq, 1 + k / 4);
    EXPECT_EQ(s.inceptor_first_tick, k / 4 * 4) << k;
  }
}

TEST(FlightStep, ACockpitSampleFliesWhenTheAutomaticPilotIsOff) {
  Rig rig;
  rig.params->selection.autopilot = false;
  FlightStep f = rig.step();
  CockpitSample cs;
  cs.seq = 3;
  cs.input.axes[2] = {0.61, mission::AxisState::kValid, true};
  cs.buttons_valid = true;
  cs.trim_release = true;
  const SelectionOut c = f.select_controls(0, kDt, rig.pilot(1), &cs);
  EXPECT_TRUE(c.human_in_control);
  EXPECT_TRUE(f.flown_from_cockpit());
  EXPECT_EQ(c.stick[2], 0.61);
  EXPECT_EQ(c.stick[0], rig.pilot_trim.stick[0]) << "an axis without input keeps the trim position";
  EXPECT_TRUE(c.trim_release);
  const SimState& s = f.advance(AfcsOut{}).state;
  EXPECT_EQ(s.inceptor_seq, 3u);
  EXPECT_EQ(s.pilot_stick, c.stick);
}

TEST(FlightStep, AnInstructorsWindIsFlownIntoAtOneMetrePerSecondSquared) {
  Rig rig;
  FlightStep f = rig.step();
  IosCommand w;
  w.seq = 4;
  w.what = cmd::Wind{90.0, 10.0};  // from the east, kt
  EXPECT_TRUE(f.command(w, 0.0, rig.pilot_trim.stick, nullptr));
  const frames::Vec3 target = mission::wind_ned_mps(90.0, 10.0);
  const frames::Vec3 start = mission::wind_ned_mps(rig.params->wind_from_deg, rig.params->wind_speed_kt);
  const int n = 100;
  SimState s;
  for (int k = 0; k < n; ++k) {
    f.select_controls(static_cast<std::uint64_t>(k), kDt, rig.pilot(1), nullptr);
    s = f.advance(AfcsOut{}).state;
  }
  const frames::Vec3 wind(s.wind_ned_mps[0], s.wind_ned_mps[1], s.wind_ned_mps[2]);
  EXPECT_NEAR((wind - start).norm(), n * kDt * kWindRate_mps2, 1e-9);
  EXPECT_NEAR((wind - start).normalized().dot((target - start).normalized()), 1.0, 1e-12);
  EXPECT_EQ(s.ios_seq, 4u);
}

TEST(FlightStep, AFailedInceptorAxisHoldsWhereItWasAndFailuresReachTheState) {
  Rig rig;
  FlightStep f = rig.step();
  f.select_controls(0, kDt, rig.pilot(1), nullptr);
  f.advance(AfcsOut{});
  IosCommand fail;
  fail.seq = 1;
  fail.what = cmd::Fail{Failure::kInceptor, true, 2};  // the collective
  f.command(fail, kDt, rig.pilot_trim.stick, nullptr);
  PilotOut moved = rig.pilot(2);
  moved.stick[2] += 0.1;
  moved.stick[0] += 0.05;
  const SelectionOut c = f.select_controls(1, kDt, moved, nullptr);
  EXPECT_EQ(c.stick[2], rig.pilot_trim.stick[2]) << "the failed collective holds";
  EXPECT_EQ(c.stick[0], moved.stick[0]) << "the others follow";
  fail.what = cmd::Fail{Failure::kSas, true, 0};
  f.command(fail, kDt, rig.pilot_trim.stick, nullptr);
  const SelectionOut c2 = f.select_controls(2, kDt, moved, nullptr);
  EXPECT_TRUE(c2.afcs_failed);
  const SimState& s = f.advance(AfcsOut{}).state;
  EXPECT_TRUE(s.failures.sas);
  EXPECT_EQ(s.failures.inceptor_axes, 1U << 2);
}

TEST(FlightStep, AfterARestartTheNewTrimFliesUntilThePilotAndTheAfcsHaveRestarted) {
  Rig rig;
  FlightStep f = rig.step();
  f.select_controls(0, kDt, rig.pilot(5), nullptr);
  f.advance(AfcsOut{});
  Restart r;
  r.trim = rig.pilot_trim;
  r.trim.stick[2] += 0.05;
  r.rotor = rig.trim.state.rotor;
  r.rel_x_m = -300.0;
  r.height_m = 30.0;
  f.restart(r, 5, 9);
  AfcsOut old_afcs;
  old_afcs.seq = 9;
  old_afcs.series = {0.01, 0.0, 0.0, 0.0};
  // The automatic pilot's output from before its restart: the new trim flies; the AFCS's: nothing.
  const SelectionOut c = f.select_controls(1, kDt, rig.pilot(5), nullptr);
  EXPECT_EQ(c.stick, r.trim.stick);
  const SimState& s = f.advance(old_afcs).state;
  EXPECT_EQ(s.afcs_series, (std::array<double, 4>{}));
  EXPECT_NEAR(s.mean_rel_pos_m[0], -300.0, 0.5) << "placed relative to the spot";
  EXPECT_NEAR(s.wheel_height_over_mean_deck_m, 30.0, 0.5);
  // Both have published again: their outputs fly.
  PilotOut fresh = rig.pilot(6);
  fresh.stick[0] += 0.02;
  EXPECT_EQ(f.select_controls(2, kDt, fresh, nullptr).stick, fresh.stick);
  AfcsOut new_afcs = old_afcs;
  new_afcs.seq = 10;
  EXPECT_EQ(f.advance(new_afcs).state.afcs_series, new_afcs.series);
}

TEST(FlightStep, TheJudgeEndsTheMissionWhenTheModelFails) {
  if (!kTestHooks) GTEST_SKIP() << "the nan@T fault is a test build's";
  Rig rig;
  rig.params->nan_at_s = 0.0;
  FlightStep f = rig.step();
  f.select_controls(0, kDt, rig.pilot(1), nullptr);
  const FlightStep::Result& r = f.advance(AfcsOut{});
  EXPECT_NE(r.state.heli_status, 0);
  EXPECT_TRUE(r.mission->finished);
  EXPECT_EQ(r.mission->result, MissionResult::kCrashed);
}

}  // namespace
}  // namespace hsim::flight
