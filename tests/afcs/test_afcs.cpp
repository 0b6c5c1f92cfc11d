// AFCS control laws on simple plants with known behaviour. The closed-loop
// checks on the helicopter model itself are in tests/sim.
#include <gtest/gtest.h>

#include <cmath>

#include "afcs/afcs.hpp"
#include "rt/alloc_counter.hpp"

using namespace hsim::afcs;

namespace {
// Pitch short-period-like plant: q' = M_q q + M_d * delta_lon (nose-down for
// forward stick: M_d < 0), theta' = q. Hover-like bare-airframe damping
// M_q = -0.4 1/s (Padfield, Helicopter Flight Dynamics, 2nd ed., table 4B.3
// order of magnitude for a medium helicopter in hover).
struct PitchPlant {
  double q = 0.0, theta = 0.0;
  double Mq = -0.4, Md = -4.0;
  void step(double d, double dt) {
    q += (Mq * q + Md * d) * dt;
    theta += q * dt;
  }
};
Sensors sense(const PitchPlant& pl) {
  Sensors s;
  s.q_radps = pl.q;
  s.pitch_rad = pl.theta;
  s.airspeed_mps = 40.0;
  return s;
}
}  // namespace

TEST(Sas, PitchRateDampingIncreasesPlantDamping) {
  // Closed loop: q' = (M_q + M_d k_q) q: the pitch damping goes from -0.4 to
  // -(0.4 + 4 k_q) 1/s; the time constant is measured from the decay of the
  // time history and compared with that closed form.
  auto decay_time = [](bool sas) {
    Params p;
    PitchPlant pl;
    pl.q = 0.1;
    PilotInput pilot;
    State st = initial_state(p, pilot, sense(pl));
    ModeRequest m;
    m.sas = sas;
    const double dt = 0.0052;
    double t = 0.0;
    while (std::abs(pl.q) > 0.1 * std::exp(-1.0) && t < 20.0) {
      const Output o = step(p, st, m, pilot, sense(pl), dt);
      pl.step(o.control[kLon], dt);
      t += dt;
    }
    return t;
  };
  const double bare = decay_time(false);
  const double aug = decay_time(true);
  EXPECT_NEAR(bare, 1.0 / 0.4, 0.05);  // time constant 2.5 s
  const double k_q = Params{}.gains.k_q;
  EXPECT_NEAR(aug, 1.0 / (0.4 + 4.0 * k_q), 0.02 + 0.01 / (0.4 + 4.0 * k_q));
}

TEST(Sas, SeriesCommandNeverExceedsAuthority) {
  Params p;
  State st;
  ModeRequest m;
  m.attitude_hold = true;
  PilotInput pilot;
  Sensors s;
  s.q_radps = 5.0;  // huge rates
  s.p_radps = -5.0;
  s.r_radps = 5.0;
  s.pitch_rad = 0.5;
  st = initial_state(p, pilot, Sensors{});
  for (int i = 0; i < 1000; ++i) {
    const Output o = step(p, st, m, pilot, s, 0.0052);
    for (int a = 0; a < kAxes; ++a) {
      EXPECT_LE(std::abs(o.series[a]), p.limits.series_authority[a] + 1e-12) << a;
    }
  }
  EXPECT_GT(st.series_saturations[kLon], 0u);
}

TEST(Afcs, EngagementIsBumpless) {
  // Engaging the holds in a steady state changes the control output by less
  // than 1e-9: references synchronise to the present values.
  Params p;
  PilotInput pilot;
  pilot.stick = {0.1, -0.05, 0.55, 0.02};
  Sensors s;
  s.pitch_rad = 0.03;
  s.roll_rad = -0.02;
  s.heading_rad = 1.0;
  s.baro_altitude_m = 900.0;
  s.airspeed_mps = 41.0;
  State st = initial_state(p, pilot, s);
  ModeRequest m;
  const Output before = step(p, st, m, pilot, s, 0.0208);
  m.attitude_hold = m.altitude_hold = m.heading_hold = m.airspeed_hold = true;
  const Output after = step(p, st, m, pilot, s, 0.0208);
  for (int a = 0; a < kAxes; ++a) EXPECT_NEAR(after.control[a], before.control[a], 1e-9) << a;
  EXPECT_TRUE(after.altitude && after.heading && after.airspeed && after.attitude);
}

TEST(Afcs, DisengagementTransientIsBounded) {
  // A mode that drops out fades its series command at authority / fade_s:
  // the per-step change of any control is at most authority * dt / fade_s.
  Params p;
  PilotInput pilot;
  Sensors s;
  State st = initial_state(p, pilot, s);
  ModeRequest m;
  m.attitude_hold = true;
  s.pitch_rad = 0.2;  // large attitude error: series saturates
  const double dt = 0.0052;
  Output prev = step(p, st, m, pilot, s, dt);
  m.sas = false;
  m.attitude_hold = false;
  for (int i = 0; i < 300; ++i) {
    const Output o = step(p, st, m, pilot, s, dt);
    for (int a = 0; a < kAxes; ++a) {
      const double bound = p.limits.series_authority[a] * dt / p.limits.fade_s + 1e-12;
      EXPECT_LE(std::abs(o.control[a] - prev.control[a]), bound) << a;
    }
    prev = o;
  }
  for (int a = 0; a < kAxes; ++a) EXPECT_NEAR(prev.series[a], 0.0, 1e-12);
}

TEST(Afcs, AltitudeHoldOnAVerticalPlantSettles) {
  // Vertical plant: w' = Z_w w + Z_c (c - c_trim), h' = -w... written with
  // climb rate: hdot' = -0.35 hdot + 9 (c - 0.5) (a medium helicopter in
  // forward flight: heave damping Z_w about -0.35 1/s, Padfield table 4B).
  Params p;
  PilotInput pilot;
  Sensors s;
  s.baro_altitude_m = 300.0;
  State st = initial_state(p, pilot, s);
  ModeRequest m;
  m.altitude_hold = true;
  double h = 300.0, hdot = 0.0;
  const double dt = 0.0208;
  step(p, st, m, pilot, s, dt);  // engage at 300 m
  hdot = 2.0;                    // a gust gives 2 m/s climb
  double worst = 0.0;
  for (int i = 0; i < static_cast<int>(60.0 / dt); ++i) {
    s.baro_altitude_m = h;
    s.climb_rate_mps = hdot;
    const Output o = step(p, st, m, pilot, s, dt);
    hdot += (-0.35 * hdot + 9.0 * (o.control[kCollective] - 0.5)) * dt;
    h += hdot * dt;
    worst = std::max(worst, std::abs(h - 300.0));
  }
  EXPECT_LT(std::abs(h - 300.0), 0.2);
  EXPECT_LT(worst, 3.0);
}

TEST(Afcs, StepAllocatesNothing) {
  Params p;
  PilotInput pilot;
  Sensors s;
  State st = initial_state(p, pilot, s);
  ModeRequest m;
  m.attitude_hold = m.altitude_hold = m.heading_hold = m.airspeed_hold = true;
  hsim::rt::alloc_counter::Scope scope;
  for (int i = 0; i < 10000; ++i) {
    s.q_radps = std::sin(i * 0.01);
    step(p, st, m, pilot, s, 0.0052);
  }
  EXPECT_EQ(scope.allocations(), 0u);
}

TEST(Afcs, NonFiniteSensorsDropTheModes) {
  Params p;
  PilotInput pilot;
  Sensors s;
  State st = initial_state(p, pilot, s);
  ModeRequest m;
  m.attitude_hold = true;
  s.q_radps = std::nan("");
  const Output o = step(p, st, m, pilot, s, 0.0052);
  EXPECT_FALSE(o.sas);
  for (double c : o.control) EXPECT_TRUE(std::isfinite(c));
}

TEST(Afcs, ForceTrimReleaseMovesTheBackdrivenTrimToTheStick) {
  // With back-driven sticks the parallel trim is where the loader holds the
  // stick: held trim release makes it follow the stick at once (no rate
  // limit), and it stays there after the release; without the button it
  // does not move, and beep trim moves it at the beep rate.
  Params p;
  p.backdriven_sticks = true;
  PilotInput pilot;
  pilot.stick = {0.10, -0.05, 0.55, 0.02};
  Sensors s;
  s.airspeed_mps = 40.0;
  State st = initial_state(p, pilot, s);
  ModeRequest m;
  const double dt = 0.0208;
  pilot.stick[kLon] = 0.30;
  pilot.stick[kLat] = 0.20;
  step(p, st, m, pilot, s, dt);
  EXPECT_DOUBLE_EQ(st.trim[kLon], 0.10) << "no release, no beep: the trim stays";
  pilot.trim_release = true;
  step(p, st, m, pilot, s, dt);
  EXPECT_DOUBLE_EQ(st.trim[kLon], 0.30);
  EXPECT_DOUBLE_EQ(st.trim[kLat], 0.20);
  EXPECT_DOUBLE_EQ(st.trim[kCollective], 0.55) << "the cyclic's button leaves the collective";
  pilot.trim_release = false;
  pilot.stick[kLon] = 0.35;
  step(p, st, m, pilot, s, dt);
  EXPECT_DOUBLE_EQ(st.trim[kLon], 0.30);
  pilot.beep = {1, 0};
  for (int i = 0; i < 48; ++i) step(p, st, m, pilot, s, dt);
  EXPECT_NEAR(st.trim[kLon], 0.30 + p.limits.beep_rate_per_s * 48 * dt, 1e-9);
}
