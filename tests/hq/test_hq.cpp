// The handling-qualities analysis on a known linear system first: a
// second-order attitude response with a pure delay, swept as the aircraft
// is, must give back its closed-form frequency response and its ADS-33
// bandwidth and phase delay to within a few per cent.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdint>
#include <numbers>
#include <vector>

#include "control_system/actuator.hpp"
#include "control_system/delay.hpp"
#include "hq/ads33.hpp"
#include "hq/chirp.hpp"
#include "hq/frequency_response.hpp"

namespace hsim::hq {
namespace {

constexpr double kPi = std::numbers::pi;

// G(s) = wn^2 e^(-tau s) / (s^2 + 2 zeta wn s + wn^2): phase in degrees, unwrapped.
struct Known {
  double wn = 4.0, zeta = 0.6, tau = 0.1;
  std::complex<double> g(double w) const {
    const std::complex<double> s(0.0, w);
    return wn * wn * std::exp(-tau * s) / (s * s + 2.0 * zeta * wn * s + wn * wn);
  }
  double phase_deg(double w) const {
    return (-std::atan2(2.0 * zeta * wn * w, wn * wn - w * w) - w * tau) * 180.0 / kPi;
  }
  double gain_db(double w) const { return 20.0 * std::log10(std::abs(g(w))); }
  // Bisection for the frequency in [lo, hi] where f(w) = 0 (f falling).
  template <class F>
  static double root(F f, double lo, double hi) {
    for (int i = 0; i < 200; ++i) {
      const double mid = 0.5 * (lo + hi);
      (f(mid) > 0.0 ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
  }
};

struct Record {
  std::vector<double> u, y;
};

// The chirp through the system sampled at dt: the input held over each
// step (the actuator's exact hold-equivalent), then the delay in whole
// ticks; a little deterministic noise on the output.
Record sweep(const Known& k, double dt, std::size_t delay_ticks, double noise) {
  control_system::ActuatorParams ap;
  ap.natural_frequency_radps = k.wn;
  ap.damping_ratio = k.zeta;
  control_system::Actuator sys(ap, dt);
  sys.reset(0.0);
  control_system::TickDelay<double> delay(delay_ticks, 0.0);
  Chirp c;
  c.w_min_radps = 0.1;
  c.w_max_radps = 25.0;
  c.duration_s = 90.0;
  Record r;
  std::uint64_t lcg = 12345;
  const auto n = static_cast<std::size_t>(c.duration_s / dt) + 1;
  for (std::size_t i = 0; i < n; ++i) {
    const double u = c.value(static_cast<double>(i) * dt);
    lcg = lcg * 6364136223846793005ULL + 1442695040888963407ULL;
    const double e = noise * (static_cast<double>(lcg >> 11) / 9007199254740992.0 - 0.5);
    r.u.push_back(u);
    r.y.push_back(sys.position() + e);  // the output at the sample, before this step's input acts
    sys.step(delay.step(u));
  }
  return r;
}

TEST(Chirp, SweepsLogarithmicallyAndFadesAtBothEnds) {
  Chirp c;
  EXPECT_DOUBLE_EQ(c.value(0.0), 0.0);
  EXPECT_DOUBLE_EQ(c.value(c.duration_s), 0.0);
  EXPECT_NEAR(c.frequency_radps(45.0), std::sqrt(0.1 * 20.0), 1e-12);
  // The instantaneous frequency is the phase's derivative: count the zero
  // crossings in a second around t = 60 s (w = 0.1 * 200^(2/3) = 3.42 rad/s).
  int crossings = 0;
  for (double t = 59.5; t < 60.5; t += 1e-4) crossings += (c.value(t) > 0.0) != (c.value(t + 1e-4) > 0.0);
  EXPECT_NEAR(crossings, 2.0 * c.frequency_radps(60.0) / (2.0 * kPi), 1.0);
}

TEST(FrequencyResponse, RecoversASecondOrderSystemWithDelayAndItsAds33Figures) {
  const Known k;
  const double dt = 0.01;
  const Record r = sweep(k, dt, 10, 0.002);  // 10 ticks: 0.1 s  // 10 ticks: 0.1 s
  const FrequencyResponse f = estimate_frequency_response(r.u, r.y, dt, {0.1, 25.0});
  ASSERT_GT(f.w_radps.size(), 60u);
  EXPECT_NEAR(f.w_radps.front(), 6.0 * 2.0 * kPi / 60.0, 0.05) << "six periods of the longest window";
  // The sampled system: the delay plus the hold's half step (a held input
  // lags the samples by dt / 2 in phase).
  Known eff = k;
  eff.tau = k.tau + 0.5 * dt;
  double worst_gain = 0.0, worst_phase = 0.0;
  for (std::size_t i = 0; i < f.w_radps.size(); ++i) {
    const double w = f.w_radps[i];
    if (w > 20.0) continue;
    worst_gain = std::max(worst_gain, std::abs(f.gain_db[i] - eff.gain_db(w)));
    worst_phase = std::max(worst_phase, std::abs(f.phase_deg[i] - eff.phase_deg(w)));
    EXPECT_GT(f.coherence[i], 0.95) << w;
  }
  // The estimate's own bias: a chirp is not stationary within a window (the
  // output's content at w comes a group delay after the input's, where the
  // window weighs it differently): measured 0.50 dB and 3.2 deg at most, at
  // 20 rad/s, the same with a step of 2.5 ms; the metrics below, which use 2 to 15
  // rad/s, are within 2 %.
  EXPECT_LT(worst_gain, 0.75) << "dB";
  EXPECT_LT(worst_phase, 4.0) << "deg";

  // The closed forms of the ADS-33 figures of the sampled system.
  const double w180 = Known::root([&](double w) { return eff.phase_deg(w) + 180.0; }, 1.0, 20.0);
  const double wbw_phase = Known::root([&](double w) { return eff.phase_deg(w) + 135.0; }, 0.5, w180);
  const double g180 = eff.gain_db(w180);
  const double tau_p = -(eff.phase_deg(2.0 * w180) + 180.0) / (57.3 * 2.0 * w180);
  const AttitudeMetrics m = attitude_metrics(f);
  EXPECT_NEAR(m.w180_radps, w180, 0.02 * w180);
  EXPECT_NEAR(m.bandwidth_phase_radps, wbw_phase, 0.02 * wbw_phase);
  EXPECT_NEAR(m.phase_delay_s, tau_p, 0.05 * tau_p);
  // The least-squares line's figure: the phase is nearly straight there, so
  // close to the two-point one (the closed form's own line, by the same fit).
  double sw = 0, sp = 0, sww = 0, swp = 0;
  int n = 0;
  for (double w = w180; w <= 2.0 * w180; w += 0.01 * w180, ++n) {
    sw += w, sp += eff.phase_deg(w), sww += w * w, swp += w * eff.phase_deg(w);
  }
  const double tau_fit = -((swp - sw * sp / n) / (sww - sw * sw / n)) / (2.0 * 57.3);
  EXPECT_NEAR(m.phase_delay_fit_s, tau_fit, 0.05 * tau_fit);
  EXPECT_GT(m.phase_fit_r2, 0.99);
  // This response's gain never rises 6 dB above its value at w180 below it
  // unless the closed form says so too.
  if (eff.gain_db(0.1) > g180 + 6.0) {
    const double wbw_gain = Known::root([&](double w) { return eff.gain_db(w) - (g180 + 6.0); }, 0.1, w180);
    EXPECT_NEAR(m.bandwidth_gain_radps, wbw_gain, 0.03 * wbw_gain);
  } else {
    EXPECT_TRUE(std::isnan(m.bandwidth_gain_radps));
  }
  EXPECT_NEAR(m.bandwidth_radps,
              std::isnan(m.bandwidth_gain_radps) ? wbw_phase : std::min(wbw_phase, m.bandwidth_gain_radps),
              0.02 * wbw_phase);
  // And the delay itself: the phase beyond the delay-free system's is w tau.
  Known no_delay = eff;
  no_delay.tau = 0.0;
  const double w = 8.0;
  EXPECT_NEAR((no_delay.phase_deg(w) - f.phase_deg_at(w)) * kPi / 180.0 / w, eff.tau, 0.05 * eff.tau);
  std::printf("known system: w180 %.3f (closed form %.3f) rad/s, bw phase %.3f (%.3f), tau_p %.4f (%.4f) s\n",
              m.w180_radps, w180, m.bandwidth_phase_radps, wbw_phase, m.phase_delay_s, tau_p);
}

TEST(FrequencyResponse, MoreDelayGivesMorePhaseDelayByTheClosedForm) {
  // 0.1 s more delay: the same system's tau_p grows as the closed form says.
  const double dt = 0.01;
  Known k;
  for (std::size_t ticks : {0u, 10u, 20u}) {
    const Record r = sweep(k, dt, ticks, 0.0);
    const AttitudeMetrics m = attitude_metrics(estimate_frequency_response(r.u, r.y, dt, {0.1, 25.0}));
    Known eff = k;
    eff.tau = static_cast<double>(ticks) * dt + 0.5 * dt;
    const double w180 = Known::root([&](double w) { return eff.phase_deg(w) + 180.0; }, 1.0, 24.0);
    const double tau_p = -(eff.phase_deg(2.0 * w180) + 180.0) / (57.3 * 2.0 * w180);
    if (2.0 * w180 > 25.0) continue;  // beyond the sweep: not measurable, as on an aircraft
    EXPECT_NEAR(m.phase_delay_s, tau_p, 0.05 * tau_p) << ticks;
    EXPECT_NEAR(m.w180_radps, w180, 0.02 * w180) << ticks;
  }
}

TEST(FrequencyResponse, TheHeaveFitRecoversAFirstOrderLagWithDelay) {
  // hdot / delta = 0.3 e^(-0.08 s) / (2.5 s + 1), the input held and the
  // delay 8 ticks of 10 ms (plus the hold's half step): the fit over the
  // estimate's range to 5 rad/s (0.63 rad/s up: above the lag's corner,
  // 0.4 rad/s) gives back K, T and tau.
  const double dt = 0.01, T = 2.5, K = 0.3;
  Chirp c;
  c.duration_s = 90.0;
  control_system::TickDelay<double> delay(8, 0.0);
  const double a = std::exp(-dt / T);
  double y = 0.0;
  std::vector<double> u, out;
  for (double t = 0.0; t <= c.duration_s; t += dt) {
    const double x = c.value(t);
    u.push_back(x);
    out.push_back(y);
    y = a * y + (1.0 - a) * K * delay.step(x);  // exact for the held input
  }
  const FrequencyResponse fr = estimate_frequency_response(u, out, dt);
  const FirstOrderFit f = fit_first_order_delay(fr, 5.0);
  EXPECT_NEAR(f.gain, K, 0.02 * K);
  EXPECT_NEAR(f.time_constant_s, T, 0.03 * T);
  EXPECT_NEAR(f.delay_s, 0.085, 0.006) << "0.08 s and the hold's 5 ms";
  EXPECT_LT(f.rms_relative_error, 0.05);
}

}  // namespace
}  // namespace hsim::hq
