// Guidance and pilot loops on a linear helicopter-like plant (attitude
// dynamics with rate damping, translational acceleration from attitude,
// first-order heave). The landings of the full model are in tests/sim.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "pilot/pilot.hpp"
#include "rt/alloc_counter.hpp"

using namespace hsim::pilot;

namespace {
constexpr double kG = 9.80665;

// Small-perturbation hover model about a trim (Padfield, Helicopter Flight
// Dynamics, 2nd ed., ch. 4, hover derivatives of a medium helicopter, orders
// of magnitude): M_q -0.6, M_lon -4 1/s^2 per unit stick; L_p -2,
// L_lat 6; Z_w -0.3, Z_col 12 m/s^2 per unit collective; N_r -0.4, N_ped 2.
struct Plant {
  double x = 0, y = 0, h = 0, vx = 0, vy = 0, climb = 0;
  double theta = 0, phi = 0, q = 0, p = 0, psi = 0, r = 0;
  void step(const std::array<double, 4>& u, const Trim& trim, double dt) {
    q += (-0.6 * q - 4.0 * (u[0] - trim.stick[0])) * dt;
    p += (-2.0 * p + 6.0 * (u[1] - trim.stick[1])) * dt;
    r += (-0.4 * r + 2.0 * (u[3] - trim.stick[3])) * dt;
    theta += q * dt;
    phi += p * dt;
    psi += r * dt;
    const double ax = -kG * std::tan(theta - trim.pitch_rad) - 0.05 * vx;
    const double ay = kG * std::tan(phi - trim.roll_rad) - 0.05 * vy;
    // Heading axes to guidance axes (ship heading 0).
    vx += (std::cos(psi) * ax - std::sin(psi) * ay) * dt;
    vy += (std::sin(psi) * ax + std::cos(psi) * ay) * dt;
    x += vx * dt;
    y += vy * dt;
    climb += (-0.3 * climb + 12.0 * (u[2] - trim.stick[2])) * dt;
    h += climb * dt;
  }
  Situation sense(bool period, bool contact) const {
    Situation s;
    s.rel_position_m = {x, y, -h};
    s.rel_velocity_mps = {vx, vy, -climb};
    s.height_over_deck_m = h;
    s.roll_rad = phi;
    s.pitch_rad = theta;
    s.heading_rad = psi;
    s.p_radps = p;
    s.q_radps = q;
    s.r_radps = r;
    s.landing_period = period;
    s.wheels_in_contact = contact ? 3 : 0;
    return s;
  }
};

struct Landing {
  bool landed = false;
  double x = 0, y = 0, sink = 0, t = 0;
  int phases_seen = 0;
  bool waved_off = false;
};

Landing fly(Approach a, double x0, double y0, double h0, double vx0, bool ever_period, double period_after_s) {
  Params par;
  par.approach = a;
  Trim trim;
  trim.stick = {0.05, 0.02, 0.55, 0.1};
  trim.pitch_rad = 0.03;
  trim.roll_rad = -0.02;
  Plant pl;
  pl.x = x0;
  pl.y = y0;
  pl.h = h0;
  pl.vx = vx0;
  pl.theta = trim.pitch_rad;
  pl.phi = trim.roll_rad;
  State st;
  const double dt = 0.0208;
  Landing out;
  unsigned seen = 0;
  for (double t = 0.0; t < 400.0; t += dt) {
    const bool period = ever_period && t > period_after_s;
    const Command c = step(par, trim, st, pl.sense(period, pl.h <= 0.0), dt);
    seen |= 1u << static_cast<unsigned>(c.phase);
    if (c.phase == Phase::kWaveOff) out.waved_off = true;
    if (pl.h <= 0.0 && !out.landed) {
      out.landed = true;
      out.x = pl.x;
      out.y = pl.y;
      out.sink = pl.climb;
      out.t = t;
      break;
    }
    pl.step(c.stick, trim, dt);
  }
  for (unsigned b = 0; b < 16; ++b) out.phases_seen += (seen >> b) & 1u;
  return out;
}
}  // namespace

TEST(Pilot, PortQuarterApproachLandsOnTheSpot) {
  // Start 200 m astern and 120 m to port, 40 m up, closing at 12 m/s.
  const Landing l = fly(Approach::kPortQuarter, -200.0, -120.0, 40.0, 12.0, true, 0.0);
  ASSERT_TRUE(l.landed);
  RecordProperty("touchdown_time_s", std::to_string(l.t));
  std::printf("port quarter: touchdown at %.1f s, %.2f m from the spot, sink %.2f m/s\n", l.t, std::hypot(l.x, l.y),
              l.sink);
  EXPECT_GT(l.t, 30.0);                  // 230 m at <= 20 m/s plus the mission task elements
  EXPECT_LT(std::hypot(l.x, l.y), 0.5);  // criterion of the missions: 2 m
  EXPECT_GT(l.sink, -1.5);               // sink rate below 1.5 m/s
  EXPECT_GE(l.phases_seen, 6);           // approach .. descend all visited
}

TEST(Pilot, SternApproachLandsOnTheSpot) {
  const Landing l = fly(Approach::kStern, -250.0, 0.0, 30.0, 10.0, true, 0.0);
  ASSERT_TRUE(l.landed);
  EXPECT_LT(std::hypot(l.x, l.y), 0.5);
  EXPECT_GT(l.sink, -1.5);
}

TEST(Pilot, WaitsForALandingPeriod) {
  const Landing early = fly(Approach::kStern, -60.0, 0.0, 10.0, 0.0, true, 0.0);
  const Landing late = fly(Approach::kStern, -60.0, 0.0, 10.0, 0.0, true, 90.0);
  ASSERT_TRUE(early.landed && late.landed);
  EXPECT_GT(late.t, 90.0);
  EXPECT_LT(early.t, late.t);
}

TEST(Pilot, WavesOffWithoutALandingPeriod) {
  const Landing l = fly(Approach::kStern, -60.0, 0.0, 10.0, 0.0, false, 0.0);
  EXPECT_FALSE(l.landed);
  EXPECT_TRUE(l.waved_off);
}

TEST(Pilot, StepAllocatesNothingAndSurvivesNaN) {
  Params par;
  Trim trim;
  State st;
  Situation s;
  hsim::rt::alloc_counter::Scope scope;
  for (int i = 0; i < 1000; ++i) step(par, trim, st, s, 0.02);
  EXPECT_EQ(scope.allocations(), 0u);
  s.rel_position_m[0] = std::nan("");
  const Command c = step(par, trim, st, s, 0.02);
  for (double v : c.stick) EXPECT_TRUE(std::isfinite(v));
}
