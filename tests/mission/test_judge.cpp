// The mission judge on hand-made step facts: every way a mission ends.
#include <gtest/gtest.h>

#include <cstring>

#include "mission/judge.hpp"

namespace {
using namespace hsim;
using mission::MissionResult;

constexpr double kDt = 0.0026;

mission::StepFacts flying(double t) {
  mission::StepFacts f;
  f.t_s = t;
  f.down_m = -30.0;
  f.legs_total = 3;
  f.wheel_height_over_deck_m = 20.0;
  return f;
}

contact::LandingMetrics touchdown(double sink_mps, double roll_rad = 0.0) {
  contact::LandingMetrics lm;
  lm.touched_down = true;
  lm.surface = contact::SurfaceKind::kDeck;
  lm.leg_count = 3;
  for (std::size_t i = 0; i < 3; ++i) lm.legs[i] = {true, 10.0, sink_mps, 0.3, 1e4};
  lm.x_from_spot_m = 0.3;
  lm.y_from_spot_m = 0.4;
  lm.roll_rel_deck_rad = roll_rad;
  lm.stayed_on_deck = true;
  return lm;
}

const ship::MonitorOutput kDeck{};
const mission::Takeover kNobody{};
}  // namespace

TEST(MissionJudge, InProgressUntilTheTimeOut) {
  mission::MissionJudge j({5.0, 10.0});
  EXPECT_EQ(j.step(flying(9.0), {}, kDeck, kNobody).result, MissionResult::kInProgress);
  EXPECT_FALSE(j.status().finished);
  const mission::MissionStatus& m = j.step(flying(10.0), {}, kDeck, kNobody);
  EXPECT_EQ(m.result, MissionResult::kTimedOut);
  EXPECT_TRUE(m.finished);
  EXPECT_STREQ(m.reason, "time-out before the mission ended");
}

TEST(MissionJudge, LandedAfterHoldingOnTheDeck) {
  mission::MissionJudge j({5.0, 100.0});
  ship::MonitorOutput deck;
  deck.roll_deg = 1.5;
  deck.pitch_deg = -0.5;
  const contact::LandingMetrics lm = touchdown(1.2);
  mission::StepFacts f = flying(10.0);
  f.legs_on_deck = 3;
  f.wheel_height_over_deck_m = 0.0;
  const mission::MissionStatus& first = j.step(f, lm, deck, kNobody);
  EXPECT_EQ(first.result, MissionResult::kInProgress);
  EXPECT_DOUBLE_EQ(first.rel_vertical_speed_at_td_mps, 1.2);
  EXPECT_DOUBLE_EQ(first.position_error_at_td_m, 0.5);
  EXPECT_DOUBLE_EQ(first.deck_roll_at_td_deg, 1.5);
  EXPECT_TRUE(first.all_wheels_down);
  f.t_s = 14.99;
  EXPECT_FALSE(j.step(f, lm, deck, kNobody).finished);
  f.t_s = 15.0;
  const mission::MissionStatus& m = j.step(f, lm, deck, kNobody);
  EXPECT_EQ(m.result, MissionResult::kLanded);
  EXPECT_TRUE(m.finished);
  EXPECT_DOUBLE_EQ(m.time_on_deck_s, 5.0);
  // Once finished, nothing changes it.
  f.t_s = 200.0;
  EXPECT_EQ(j.step(f, touchdown(9.0), deck, kNobody).result, MissionResult::kLanded);
}

TEST(MissionJudge, AHardLandingOrARollOverIsACrash) {
  mission::MissionJudge hard({5.0, 100.0});
  EXPECT_EQ(hard.step(flying(10.0), touchdown(3.1), kDeck, kNobody).result, MissionResult::kCrashed);
  EXPECT_STREQ(hard.status().reason, "hard landing: sink speed above 3 m/s");
  mission::MissionJudge roll({5.0, 100.0});
  EXPECT_EQ(roll.step(flying(10.0), touchdown(1.0, 0.36), kDeck, kNobody).result, MissionResult::kCrashed);
  EXPECT_STREQ(roll.status().reason, "roll-over on the deck");
}

TEST(MissionJudge, LeavingTheDeckAfterTouchdownIsACrash) {
  mission::MissionJudge j({5.0, 100.0});
  contact::LandingMetrics lm = touchdown(1.0);
  mission::StepFacts f = flying(10.0);
  f.legs_on_deck = 3;
  j.step(f, lm, kDeck, kNobody);
  lm.stayed_on_deck = false;
  f.t_s += kDt;
  EXPECT_EQ(j.step(f, lm, kDeck, kNobody).result, MissionResult::kCrashed);
  EXPECT_STREQ(j.status().reason, "left the deck after touchdown");
}

TEST(MissionJudge, TheSeaIsADitchingAndAModelFailureACrash) {
  mission::MissionJudge sea({5.0, 100.0});
  mission::StepFacts f = flying(3.0);
  f.down_m = 0.01;
  EXPECT_EQ(sea.step(f, {}, kDeck, kNobody).result, MissionResult::kDitched);
  mission::MissionJudge model({5.0, 100.0});
  f = flying(3.0);
  f.heli_status = heli::Status::nan_inflow;
  EXPECT_EQ(model.step(f, {}, kDeck, kNobody).result, MissionResult::kCrashed);
  EXPECT_EQ(model.status().heli_status, heli::Status::nan_inflow);
  EXPECT_STREQ(model.status().reason, heli::to_string(heli::Status::nan_inflow));
}

TEST(MissionJudge, AWaveOffCountsWhileTheAutomaticPilotFliesAndEndsAbove25m) {
  mission::MissionJudge j({5.0, 100.0});
  mission::StepFacts f = flying(20.0);
  f.autopilot_waves_off = true;
  f.wheel_height_over_deck_m = 10.0;
  EXPECT_EQ(j.step(f, {}, kDeck, kNobody).result, MissionResult::kWavedOff);
  EXPECT_FALSE(j.status().finished);
  f.t_s = 25.0;
  f.wheel_height_over_deck_m = 25.5;
  EXPECT_TRUE(j.step(f, {}, kDeck, kNobody).finished);
  // A human flying: the automatic pilot's phase decides nothing.
  mission::MissionJudge h({5.0, 100.0});
  f.human_in_control = true;
  EXPECT_EQ(h.step(f, {}, kDeck, kNobody).result, MissionResult::kInProgress);
}

TEST(MissionJudge, TheTakeoverIsReported) {
  mission::MissionJudge j({5.0, 100.0});
  const mission::MissionStatus& m = j.step(flying(1.0), {}, kDeck, {true, 0.8, 2});
  EXPECT_TRUE(m.taken_over);
  EXPECT_DOUBLE_EQ(m.takeover_time_s, 0.8);
  EXPECT_EQ(m.takeover_axis, 2);
}
