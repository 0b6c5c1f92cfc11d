// The control system's parts (models/control_system): the servo actuator against
// its closed forms, its rate limit and stops, whole-tick transport delays,
// and the swashplate's mixing geometry with its phase angle.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>
#include <vector>

#include "control_system/actuator.hpp"
#include "control_system/control_system.hpp"
#include "control_system/delay.hpp"
#include "control_system/swashplate.hpp"
#include "rt/alloc_counter.hpp"

namespace hsim::control_system {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDt = 2.6e-3;  // the dynamics step (seed paper, eq. 1)

ActuatorParams second_order(double wn, double zeta) {
  ActuatorParams p;
  p.natural_frequency_radps = wn;
  p.damping_ratio = zeta;
  return p;
}

TEST(Actuator, StepResponseIsTheClosedForm) {
  // A unit step held: the zero-order-hold discretisation is exact at the
  // samples, x(t) = 1 - e^(-zeta wn t) (cos wd t + zeta / sqrt(1 - zeta^2) sin wd t),
  // wd = wn sqrt(1 - zeta^2) (Ogata, Modern Control Engineering, 5th ed., 5-3).
  for (const double zeta : {0.3, 0.7}) {
    const double wn = 40.0;
    Actuator a(second_order(wn, zeta), kDt);
    const double wd = wn * std::sqrt(1.0 - zeta * zeta);
    double worst = 0.0;
    for (int k = 1; k <= 400; ++k) {
      const double x = a.step(1.0);
      const double t = k * kDt;
      const double exact =
          1.0 - std::exp(-zeta * wn * t) * (std::cos(wd * t) + zeta / std::sqrt(1.0 - zeta * zeta) * std::sin(wd * t));
      worst = std::max(worst, std::abs(x - exact));
    }
    EXPECT_LT(worst, 1e-12) << "zeta " << zeta;
    EXPECT_FALSE(a.rate_limited());
    EXPECT_EQ(a.rate_limited_steps(), 0u);
  }
}

TEST(Actuator, GainAndPhaseAtTheNaturalFrequency) {
  // At w = wn, H(jw) = 1 / (2 zeta j): gain 1 / (2 zeta), phase -90 deg; the
  // command held over each step lags a further w dt / 2 (the hold's own delay).
  const double wn = 30.0, zeta = 0.5;
  Actuator a(second_order(wn, zeta), kDt);
  std::complex<double> in{}, out{};
  const int settle = static_cast<int>(2.0 / kDt), n = static_cast<int>(20 * 2 * kPi / wn / kDt);
  for (int k = 0; k < settle + n; ++k) {
    const double t = k * kDt, u = std::sin(wn * t);
    const double x = a.step(u);
    if (k >= settle) {
      const std::complex<double> e = std::polar(1.0, -wn * (t + kDt));  // x is at the end of the step
      out += x * e;
      in += std::sin(wn * (t + kDt)) * e;
    }
  }
  const std::complex<double> h = out / in;
  EXPECT_NEAR(std::abs(h), 1.0 / (2.0 * zeta), 0.01);
  EXPECT_NEAR(std::arg(h) * 180.0 / kPi, -90.0 - wn * kDt / 2.0 * 180.0 / kPi, 0.5);
}

TEST(Actuator, RateLimitRampsAtTheLimit) {
  // A step of 1 against a rate limit of 0.5 per second: while the limit
  // binds, every step moves exactly 0.5 dt; the move takes about 2 s
  // instead of the linear system's 0.1 s.
  ActuatorParams p = second_order(40.0, 0.7);
  p.rate_limit_per_s = 0.5;
  Actuator a(p, kDt);
  double prev = 0.0, t_half = -1.0;
  int ramp_steps = 0;
  for (int k = 1; k <= static_cast<int>(3.0 / kDt); ++k) {
    const double x = a.step(1.0);
    if (a.rate_limited()) {
      EXPECT_NEAR(x - prev, 0.5 * kDt, 1e-15) << "step " << k;
      ++ramp_steps;
    }
    EXPECT_LE(std::abs(a.rate()), 0.5 + 1e-12);
    if (t_half < 0.0 && x >= 0.5) t_half = k * kDt;
    prev = x;
  }
  EXPECT_NEAR(t_half, 1.0, 0.01);
  EXPECT_GT(ramp_steps, static_cast<int>(1.8 / kDt));
  EXPECT_EQ(a.rate_limited_steps(), static_cast<std::uint64_t>(ramp_steps));
  EXPECT_NEAR(a.position(), 1.0, 1e-3);
}

TEST(Actuator, StopsAtTheEndsOfItsStroke) {
  ActuatorParams p = second_order(40.0, 0.7);
  p.position_min = -0.02;
  p.position_max = 0.03;
  Actuator a(p, kDt);
  for (int k = 0; k < 500; ++k) a.step(0.1);
  EXPECT_EQ(a.position(), 0.03);
  EXPECT_EQ(a.rate(), 0.0);
  EXPECT_TRUE(a.at_stop());
  for (int k = 0; k < 500; ++k) a.step(0.0);
  EXPECT_NEAR(a.position(), 0.0, 1e-9);
  EXPECT_FALSE(a.at_stop());
  a.reset(-1.0);
  EXPECT_EQ(a.position(), -0.02);
}

TEST(Actuator, StepsWithoutAllocating) {
  ActuatorParams p = second_order(40.0, 0.7);
  p.rate_limit_per_s = 0.5;
  Actuator a(p, kDt);
  TickDelay<double> d(7);
  hsim::rt::alloc_counter::Scope scope;
  double s = 0.0;
  for (int k = 0; k < 10000; ++k) s += a.step(d.step(std::sin(0.01 * k)));
  EXPECT_EQ(scope.allocations(), 0u);
  EXPECT_TRUE(std::isfinite(s));
}

TEST(Actuator, RefusesWhatIsNotAnActuator) {
  ActuatorParams p = second_order(-5.0, 0.7);
  ASSERT_TRUE(p.validate());
  EXPECT_EQ(p.validate()->key, "natural_frequency_radps");
  p = second_order(40.0, 0.0);
  ASSERT_TRUE(p.validate());
  EXPECT_EQ(p.validate()->key, "damping_ratio");
  p = second_order(40.0, 0.7);
  p.rate_limit_per_s = 0.0;
  ASSERT_TRUE(p.validate());
  EXPECT_EQ(p.validate()->key, "rate_limit_per_s");
  p = second_order(40.0, 0.7);
  p.position_min = 0.1;
  p.position_max = 0.1;
  ASSERT_TRUE(p.validate());
  EXPECT_FALSE(second_order(40.0, 0.7).validate());
}

TEST(Delay, ExactlyTheGivenWholeTicks) {
  for (const std::size_t n : {std::size_t{0}, std::size_t{1}, std::size_t{5}, std::size_t{38}}) {
    TickDelay<int> d(n, -1);
    EXPECT_EQ(d.ticks(), n);
    for (int k = 0; k < 200; ++k) {
      const int out = d.step(k);
      EXPECT_EQ(out, k >= static_cast<int>(n) ? k - static_cast<int>(n) : -1) << "delay " << n << ", step " << k;
    }
    d.fill(7);
    EXPECT_EQ(d.step(1000), n == 0 ? 1000 : 7);
  }
}

TEST(Delay, SecondsMustBeWholeTicks) {
  std::size_t n = 99;
  std::string why;
  EXPECT_TRUE(delay_ticks(0.013, kDt, n, why));  // 5 ticks of 2.6 ms
  EXPECT_EQ(n, 5u);
  EXPECT_TRUE(delay_ticks(0.0, kDt, n, why));
  EXPECT_EQ(n, 0u);
  EXPECT_FALSE(delay_ticks(0.014, kDt, n, why));
  EXPECT_NE(why.find("not a whole number of ticks of 2.6 ms"), std::string::npos) << why;
  EXPECT_NE(why.find("0.013 or 0.0156 s would be"), std::string::npos) << why;
  EXPECT_FALSE(delay_ticks(-0.0026, kDt, n, why));
  EXPECT_FALSE(delay_ticks(std::nan(""), kDt, n, why));
}

SwashplateParams plate(double phase_deg) {
  SwashplateParams p;
  p.actuator_azimuth_deg = {180.0, 60.0, 300.0};
  p.pitch_per_m_radpm = 2.0;
  p.phase_deg = phase_deg;
  return p;
}

TEST(Swashplate, MixesAndUnmixesTheBladePitch) {
  // Without a phase angle the blades get what the stick asks; each actuator
  // holds the plate at its own azimuth: pure collective moves all three
  // equally, pure cyclic tilts the plate about the rotor axis.
  const Swashplate s(plate(0.0));
  const CyclicPitch ask{0.2, -0.05, 0.08};
  const CyclicPitch got = s.blade_pitch(s.extensions(ask));
  EXPECT_NEAR(got.theta0_rad, ask.theta0_rad, 1e-15);
  EXPECT_NEAR(got.theta1c_rad, ask.theta1c_rad, 1e-15);
  EXPECT_NEAR(got.theta1s_rad, ask.theta1s_rad, 1e-15);
  const auto h0 = s.extensions({0.2, 0.0, 0.0});
  for (double h : h0) EXPECT_NEAR(h, 0.1, 1e-15);
  // theta1c alone: z(psi) = (theta1c / k) cos psi at each actuator.
  const auto hc = s.extensions({0.0, 0.1, 0.0});
  EXPECT_NEAR(hc[0], 0.05 * std::cos(kPi), 1e-15);
  EXPECT_NEAR(hc[1], 0.05 * std::cos(kPi / 3.0), 1e-15);
  EXPECT_NEAR(hc[2], 0.05 * std::cos(5.0 * kPi / 3.0), 1e-15);
}

TEST(Swashplate, ThePhaseAngleRotatesTheCyclic) {
  // theta1c = theta1c* cos G + theta1s* sin G, theta1s = theta1s* cos G - theta1c* sin G:
  // the cyclic the blades see is the stick's turned by G, its size unchanged.
  for (const double g : {10.0, -25.0, 90.0}) {
    const Swashplate s(plate(g));
    const CyclicPitch ask{0.15, 0.03, -0.07};
    const CyclicPitch got = s.blade_pitch(s.extensions(ask));
    const double c = std::cos(g * kPi / 180.0), sn = std::sin(g * kPi / 180.0);
    EXPECT_NEAR(got.theta0_rad, 0.15, 1e-15);
    EXPECT_NEAR(got.theta1c_rad, 0.03 * c - 0.07 * sn, 1e-15) << g;
    EXPECT_NEAR(got.theta1s_rad, -0.07 * c - 0.03 * sn, 1e-15) << g;
    EXPECT_NEAR(std::hypot(got.theta1c_rad, got.theta1s_rad), std::hypot(0.03, 0.07), 1e-15);
  }
}

TEST(Swashplate, ARateLimitedActuatorCouplesTheAxes) {
  // A collective step of 5 deg with the actuator at 180 deg ten times slower
  // (in rate) than the other two: while it lags, the plate tilts towards it
  // and the blades see cyclic; once it has caught up the cyclic is gone.
  const Swashplate s(plate(0.0));
  ActuatorParams fast = second_order(50.0, 0.7), slow = fast;
  fast.rate_limit_per_s = 0.5;
  slow.rate_limit_per_s = 0.05;
  Actuator a0(slow, kDt), a1(fast, kDt), a2(fast, kDt);
  const auto h = s.extensions({5.0 * kPi / 180.0, 0.0, 0.0});
  double worst_cyclic = 0.0;
  CyclicPitch got;
  for (int k = 0; k < static_cast<int>(3.0 / kDt); ++k) {
    got = s.blade_pitch({a0.step(h[0]), a1.step(h[1]), a2.step(h[2])});
    worst_cyclic = std::max(worst_cyclic, std::hypot(got.theta1c_rad, got.theta1s_rad));
  }
  EXPECT_GT(worst_cyclic, 1.0 * kPi / 180.0) << "cyclic from a collective step, while one actuator lags";
  EXPECT_NEAR(got.theta0_rad, 5.0 * kPi / 180.0, 1e-6);
  EXPECT_LT(std::hypot(got.theta1c_rad, got.theta1s_rad), 1e-6) << "gone once it has caught up";
}

TEST(Swashplate, RefusesALayoutThatCannotHoldThePlate) {
  SwashplateParams p = plate(0.0);
  p.actuator_azimuth_deg = {0.0, 3.0, 180.0};
  ASSERT_TRUE(p.validate());
  EXPECT_EQ(p.validate()->key, "actuator_azimuth_deg");
  p = plate(120.0);
  ASSERT_TRUE(p.validate());
  EXPECT_EQ(p.validate()->key, "phase_deg");
  p = plate(0.0);
  p.pitch_per_m_radpm = 0.0;
  ASSERT_TRUE(p.validate());
  EXPECT_FALSE(plate(0.0).validate());
}

ControlSystemParams system(std::size_t inceptor_delay, std::size_t actuator_delay) {
  ControlSystemParams p;
  p.inceptor_delay_ticks = inceptor_delay;
  p.actuator_delay_ticks = actuator_delay;
  p.swashplate = plate(0.0);
  for (ActuatorParams& a : p.main_actuators) {
    a = second_order(40.0, 0.7);
    a.rate_limit_per_s = 0.2;
  }
  p.tail_actuator = second_order(40.0, 0.7);
  return p;
}

TEST(ControlSystem, ATrimmedStartHasNoTransient) {
  ControlSystem cs(system(3, 5), kDt);
  const BladePitch trim{{0.2, -0.01, 0.03}, 0.1};
  cs.reset(trim, {0.1, 0.0, 0.5, -0.2});
  for (int k = 0; k < 2000; ++k) {
    const BladePitch got = cs.step(trim);
    ASSERT_NEAR(got.main.theta0_rad, 0.2, 1e-14) << k;
    ASSERT_NEAR(got.main.theta1c_rad, -0.01, 1e-14) << k;
    ASSERT_NEAR(got.main.theta1s_rad, 0.03, 1e-14) << k;
    ASSERT_NEAR(got.tail_rad, 0.1, 1e-14) << k;
    ASSERT_EQ(cs.rate_limited(), 0u);
    ASSERT_EQ(cs.delay_inceptors({0.1, 0.0, 0.5, -0.2})[2], 0.5);
  }
}

TEST(ControlSystem, TheDelaysAreExactWholeTicks) {
  // The same inputs through a control system with a 5-tick actuator delay
  // and one without: the delayed one's output is the other's, 5 ticks
  // later, bit for bit; the inceptor path's delay likewise (3 ticks).
  ControlSystem late(system(3, 5), kDt), now(system(0, 0), kDt);
  const BladePitch trim{{0.2, 0.0, 0.0}, 0.1};
  late.reset(trim, {});
  now.reset(trim, {});
  std::vector<BladePitch> a, b;
  std::vector<double> sa, sb;
  for (int k = 0; k < 600; ++k) {
    const double t = k * kDt;
    const BladePitch in{{0.2 + 0.05 * std::sin(3.0 * t), 0.02 * std::sin(7.0 * t), 0.03 * (k > 100 ? 1.0 : 0.0)},
                        0.1 + 0.02 * std::sin(5.0 * t)};
    a.push_back(late.step(in));
    b.push_back(now.step(in));
    const ControlSystem::Stick stick{std::sin(t), 0.0, 0.5, 0.0};
    sa.push_back(late.delay_inceptors(stick)[0]);
    sb.push_back(now.delay_inceptors(stick)[0]);
  }
  for (std::size_t k = 5; k < a.size(); ++k) {
    ASSERT_EQ(a[k].main.theta0_rad, b[k - 5].main.theta0_rad) << k;
    ASSERT_EQ(a[k].main.theta1c_rad, b[k - 5].main.theta1c_rad) << k;
    ASSERT_EQ(a[k].main.theta1s_rad, b[k - 5].main.theta1s_rad) << k;
    ASSERT_EQ(a[k].tail_rad, b[k - 5].tail_rad) << k;
  }
  for (std::size_t k = 3; k < sa.size(); ++k) ASSERT_EQ(sa[k], sb[k - 3]) << k;
  EXPECT_GT(late.rate_limited_steps()[0] + late.rate_limited_steps()[1] + late.rate_limited_steps()[2], 0u)
      << "the cyclic step drove the actuators into their rate limit";
}

TEST(ControlSystem, SaysWhichActuatorIsWrong) {
  ControlSystemParams p = system(0, 0);
  p.main_actuators[1].rate_limit_per_s = 0.0;
  ASSERT_TRUE(p.validate());
  EXPECT_EQ(p.validate()->key, "main_actuator[1].rate_limit_per_s");
  p = system(0, 0);
  p.swashplate.phase_deg = 100.0;
  ASSERT_TRUE(p.validate());
  EXPECT_EQ(p.validate()->key, "swashplate.phase_deg");
  p = system(0, 0);
  p.tail_actuator.damping_ratio = -1.0;
  ASSERT_TRUE(p.validate());
  EXPECT_EQ(p.validate()->key, "tail_actuator.damping_ratio");
  EXPECT_FALSE(system(2, 3).validate());
}

}  // namespace
}  // namespace hsim::control_system
