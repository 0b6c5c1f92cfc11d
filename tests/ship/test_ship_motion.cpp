// The ship: encounter frequency, linearity against the RAOs, spectral
// response variance, the roll oscillator, manoeuvring, determinism,
// continuity of the deck and no allocation in the step.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdio>
#include <cstring>
#include <numbers>
#include <vector>

#include <Eigen/Core>

#include "rt/alloc_counter.hpp"
#include "ship/ship_model.hpp"

using namespace hsim::ship;
constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;
constexpr double kKnot = 1852.0 / 3600.0;
constexpr double kDt = 2.6e-3;  // the dynamics step (seed paper, eq. 1)

namespace {

const Params& frigate() {
  static const Params p = default_frigate();
  return p;
}

double encounter(double w, double u, double beta_rad) { return w - w * w * u * std::cos(beta_rad) / kGravity_mps2; }

// Least-squares complex amplitude of x(t) at frequency w: x ~ Re(X e^{i w t}).
struct Fit {
  double w;
  double cc = 0, ss = 0, cs = 0;
  std::complex<double> xc{}, xs{};
  std::vector<double> ts;
};
std::complex<double> fit(const std::vector<double>& t, const std::vector<double>& x, double w) {
  // Normal equations for x = A cos wt + B sin wt; X = A - iB.
  double cc = 0, ss = 0, cs = 0, xc = 0, xs = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const double c = std::cos(w * t[i]), s = std::sin(w * t[i]);
    cc += c * c;
    ss += s * s;
    cs += c * s;
    xc += x[i] * c;
    xs += x[i] * s;
  }
  const double det = cc * ss - cs * cs;
  const double a = (xc * ss - xs * cs) / det, b = (xs * cc - xc * cs) / det;
  return {a, -b};
}

double wrap_deg(double d) { return std::remainder(d, 360.0); }

struct RegularCase {
  double period_s, speed_kt, beta_deg;
  int dof;
};

}  // namespace

TEST(Encounter, ClosedFormPeriodsAt12Knots) {
  // reference.md: at 12 kt and Tp 9.7 s, head sea Te 6.89 s, following sea
  // 16.4 s (omega_e = omega - omega^2 U cos(beta) / g, beta = 0 following).
  const double w = 2.0 * kPi / 9.7, u = 12.0 * kKnot;
  EXPECT_NEAR(2.0 * kPi / std::abs(encounter(w, u, kPi)), 6.89, 0.01);
  EXPECT_NEAR(2.0 * kPi / std::abs(encounter(w, u, 0.0)), 16.4, 0.05);
}

TEST(Encounter, MovingShipSeesTheEncounteredPeriod) {
  // The wave elevation at the moving reference point of a ship at 12 kt in a
  // regular 9.7 s wave has the encounter period: head 6.89 s, following
  // 16.38 s (closed form above; zero-crossing period over 600 s within 0.5%).
  for (double toward_deg : {180.0, 0.0}) {
    const double w = 2.0 * kPi / 9.7, u = 12.0 * kKnot;
    ShipModel ship(frigate(), Sea::regular(1.0, w, toward_deg));
    ship.reset(0.0, 0.0, 0.0, u);
    std::vector<double> ups;
    double prev = ship.state().wave_at_ship_m, tprev = 0.0;
    for (int i = 0; i < static_cast<int>(600.0 / kDt); ++i) {
      ship.step(kDt);
      const double z = ship.state().wave_at_ship_m, t = ship.state().t_s;
      if (prev < 0.0 && z >= 0.0) ups.push_back(tprev + (t - tprev) * (-prev) / (z - prev));
      prev = z;
      tprev = t;
    }
    ASSERT_GE(ups.size(), 10u);
    const double te = (ups.back() - ups.front()) / static_cast<double>(ups.size() - 1);
    const double expected = 2.0 * kPi / std::abs(encounter(w, u, toward_deg * kDeg));
    std::printf("  encountered period, waves toward %.0f deg: %.3f s (closed form %.3f s)\n", toward_deg, te, expected);
    EXPECT_NEAR(te, expected, 0.005 * expected) << "toward " << toward_deg;
  }
}

TEST(Linearity, RegularWaveSteadyResponseEqualsRao) {
  // A regular wave gives a steady response equal to the RAO at the
  // encounter frequency: amplitude within 1%, phase within 2 deg (acceptance).
  // The expected value is the table (or, for roll, the oscillator's closed
  // form) at |omega_e|; the measurement fits wave and response over the last
  // 200 s at |omega_e| (least squares), after 300 s of settling.
  const RegularCase cases[] = {
      {9.7, 12.0, 180.0, kHeave},
      {9.7, 12.0, 180.0, kPitch},
      {9.7, 0.0, 150.0, kHeave},
      {11.0, 0.0, 90.0, kRoll},
      {8.0, 12.0, 120.0, kRoll},
      {9.7, 12.0, 60.0, kRoll},
      {9.7, 12.0, 120.0, kSway},
      {14.0, 12.0, 135.0, kYaw},
      {9.7, 12.0, 150.0, kSurge},
      // omega = 1.90 rad/s > g / (U cos beta): the encounter frequency folds
      {3.3, 12.0, 45.0, kRoll},
      {3.3, 12.0, 45.0, kSway},
  };
  const Params& p = frigate();
  const RollOscillator osc = p.roll_oscillator();
  for (const RegularCase& c : cases) {
    const double w = 2.0 * kPi / c.period_s, u = c.speed_kt * kKnot;
    const double we = encounter(w, u, c.beta_deg * kDeg);
    ShipModel ship(p, Sea::regular(1.0, w, c.beta_deg));  // ship heads north, so toward = beta
    ship.reset(0.0, 0.0, 0.0, u);
    std::vector<double> t, z, x;
    const int n = static_cast<int>(500.0 / kDt);
    for (int i = 0; i < n; ++i) {
      ship.step(kDt);
      if (ship.state().t_s >= 300.0 && i % 4 == 0) {
        t.push_back(ship.state().t_s);
        z.push_back(ship.state().wave_at_ship_m);
        x.push_back(ship.state().wf[c.dof]);
      }
    }
    const double wabs = std::abs(we);
    const std::complex<double> h = fit(t, x, wabs) / fit(t, z, wabs);
    const Complex expect = c.dof == kRoll ? roll_excitation(p.hull.main, w, c.beta_deg) * osc.response(wabs)
                                          : p.rao.at(c.dof, wabs, c.beta_deg);
    // The fold conjugates the excitation's geometric factor relative to the table value: for roll the
    // oscillator responds to the excitation at |we| with the excitation's own phase sense.
    const Complex e = (c.dof == kRoll && we < 0.0)
                          ? std::conj(roll_excitation(p.hull.main, w, c.beta_deg)) * osc.response(wabs)
                          : expect;
    SCOPED_TRACE(::testing::Message() << kDofNames[c.dof] << " T " << c.period_s << " U " << c.speed_kt << " beta "
                                      << c.beta_deg << " we " << we);
    ASSERT_GT(std::abs(e), 1e-3);
    std::printf("  %-5s T %4.1f s U %4.1f kt beta %5.1f: |H| %.5f expected %.5f, phase error %.3f deg\n",
                kDofNames[c.dof], c.period_s, c.speed_kt, c.beta_deg, std::abs(h), std::abs(e),
                wrap_deg(std::arg(h) / kDeg - std::arg(e) / kDeg));
    EXPECT_NEAR(std::abs(h), std::abs(e), 0.01 * std::abs(e));
    EXPECT_NEAR(wrap_deg(std::arg(h) / kDeg - std::arg(e) / kDeg), 0.0, 2.0);
  }
}

TEST(Linearity, ResponseVarianceMatchesSpectralIntegral) {
  // var(x) = integral integral |H(|omega_e|, beta)|^2 S(omega) D(beta) domega dbeta
  // (linear response to a Gaussian sea); within 5% (acceptance), sea state 5
  // at 12 kt, mean relative heading 150 deg. The sample variance of one
  // 30-min record scatters by ~sqrt(pi / (T * bandwidth)): ~14% for the
  // resonant roll (bandwidth 2 zeta omega_n = 0.09 rad/s), ~4% for heave and
  // pitch; 48 records bring the roll's 1-sigma scatter of the mean to 2%, so
  // the 5% check is not passed by luck. Sampled at the wave nodes (0.5 s;
  // the roll oscillator sub-steps at 0.05 s), 80 x 4 components (the
  // directions are stratified-random, so few suffice without bias).
  const Params& base = frigate();
  Params p = base;
  p.waves.update_interval_s = 0.5;  // the statistics, not the interpolation, are tested here
  p.waves.coefficient_refresh_s = 1.0;
  SeaParams sp;
  SeaParams::from_sea_state(5, sp);
  sp.toward_deg = 150.0;
  sp.n_frequencies = 80;
  sp.n_directions = 4;
  const double u = 12.0 * kKnot;
  const RollOscillator osc = p.roll_oscillator();
  const double wp = 2.0 * kPi / sp.tp_s;
  // Spectral integral over the realisation's band.
  auto expected = [&](int dof) {
    const int nw = 1000, nb = 180;
    const double lo = sp.omega_min_over_peak * wp, hi = sp.omega_max_over_peak * wp;
    const double hw = (hi - lo) / nw, hb = kPi / nb;
    double sum = 0.0;
    for (int i = 0; i <= nw; ++i) {
      const double w = lo + hw * i;
      const double s = spectrum_density(sp.spectrum, sp.hs_m, sp.tp_s, sp.gamma, w);
      const double cw = (i == 0 || i == nw) ? 1.0 : (i % 2 ? 4.0 : 2.0);
      for (int j = 0; j <= nb; ++j) {
        const double d = -kPi / 2.0 + hb * j;
        const double beta = 150.0 + d / kDeg;
        const double we = std::abs(encounter(w, u, beta * kDeg));
        const Complex h =
            dof == kRoll ? roll_excitation(p.hull.main, w, beta) * osc.response(we) : p.rao.at(dof, we, beta);
        const double cb = (j == 0 || j == nb) ? 1.0 : (j % 2 ? 4.0 : 2.0);
        sum += cw * cb * std::norm(h) * s * spreading_density(sp.spreading_s, d);
      }
    }
    return sum * hw / 3.0 * hb / 3.0;
  };
  const int dofs[] = {kHeave, kRoll, kPitch};
  double var[3] = {0, 0, 0};
  const int seeds = 48;
  for (int seed = 1; seed <= seeds; ++seed) {
    sp.seed = static_cast<std::uint64_t>(seed);
    ShipModel ship(p, Sea(sp));
    ship.reset(0.0, 0.0, 0.0, u);
    double s1[3] = {0, 0, 0}, s2[3] = {0, 0, 0};
    const double dt = 0.5;
    const int n = static_cast<int>(1800.0 / dt);
    for (int i = 0; i < n; ++i) {
      ship.step(dt);
      for (int k = 0; k < 3; ++k) {
        const double x = ship.state().wf[dofs[k]];
        s1[k] += x;
        s2[k] += x * x;
      }
    }
    for (int k = 0; k < 3; ++k) var[k] += (s2[k] / n - (s1[k] / n) * (s1[k] / n)) / seeds;
  }
  for (int k = 0; k < 3; ++k) {
    const double e = expected(dofs[k]);
    std::printf("  %-5s variance: time series %.5g, spectral integral %.5g (ratio %.4f)\n", kDofNames[dofs[k]], var[k],
                e, var[k] / e);
    EXPECT_NEAR(var[k], e, 0.05 * e) << kDofNames[dofs[k]];
  }
}

TEST(Roll, NaturalPeriodAndFreeDecayDamping) {
  // Free decay in calm water from 5 deg: the damped period is
  // Tn / sqrt(1 - zeta^2) with Tn = 2 pi sqrt((I44 + A44) / C44) (within 2%,
  // acceptance), and the logarithmic decrement gives the damping ratio set
  // (zeta = delta / sqrt(4 pi^2 + delta^2); within 2% of zeta).
  for (double zeta : {0.05, 0.08, 0.15}) {
    Params p = frigate();
    p.roll.damping_ratio = zeta;
    const RollOscillator osc = p.roll_oscillator();
    const double tn = 2.0 * kPi * std::sqrt(osc.inertia_kgm2 / osc.stiffness_Nmprad);
    ShipModel ship(p, Sea::regular(0.0, 0.6, 90.0));
    ship.set_roll(5.0 * kDeg, 0.0);
    std::vector<double> ups, peaks;
    double x1 = ship.state().wf[kRoll], x2 = x1, tprev = 0.0;
    for (int i = 0; i < static_cast<int>(120.0 / kDt); ++i) {
      ship.step(kDt);
      const double x = ship.state().wf[kRoll], t = ship.state().t_s;
      if (x1 < 0.0 && x >= 0.0) ups.push_back(tprev + kDt * (-x1) / (x - x1));
      if (x1 > x2 && x1 > x && x1 > 0.0) peaks.push_back(x1);
      x2 = x1;
      x1 = x;
      tprev = t;
    }
    ASSERT_GE(ups.size(), 4u);
    ASSERT_GE(peaks.size(), 3u);
    const double td = (ups.back() - ups.front()) / static_cast<double>(ups.size() - 1);
    const double delta = std::log(peaks[0] / peaks[1]);
    const double zeta_measured = delta / std::sqrt(4.0 * kPi * kPi + delta * delta);
    EXPECT_NEAR(td * std::sqrt(1.0 - zeta_measured * zeta_measured), tn, 0.02 * tn);
    std::printf("  roll free decay zeta %.3f: Td %.4f s -> Tn %.4f s (closed form %.4f s), zeta measured %.5f\n", zeta,
                td, td * std::sqrt(1.0 - zeta_measured * zeta_measured), tn, zeta_measured);
    EXPECT_NEAR(zeta_measured, zeta, 0.02 * zeta);
  }
  // The frigate's roll period lies in the DTMB 5415 estimate 10.1-11.1 s (reference.md).
  const double t = frigate().roll_oscillator().natural_period_s();
  EXPECT_GT(t, 10.1);
  EXPECT_LT(t, 11.1);
}

TEST(ClosedForm, LongWaveLimits) {
  // Long waves: the ship follows the surface. Heave (down) = -1, pitch = wave
  // slope along the ship, roll excitation = transverse slope (k sin beta for
  // k -> 0), surge/sway = particle displacement -i cos/sin beta.
  const HullParticulars h = frigate().hull.main;
  const double w = 0.05, k = w * w / kGravity_mps2;
  const Complex heave = closed_form_rao(h, kHeave, w, 180.0);
  EXPECT_NEAR(heave.real(), -1.0, 0.01);
  const Complex pitch = closed_form_rao(h, kPitch, w, 180.0);
  EXPECT_NEAR(pitch.imag(), -k * std::cos(kPi), 0.01 * k);
  const Complex roll = roll_excitation(h, w, 90.0);
  EXPECT_NEAR(roll.imag(), k, 0.01 * k);
  EXPECT_NEAR(closed_form_rao(h, kSway, w, 90.0).imag(), -1.0, 0.01);
  EXPECT_NEAR(closed_form_rao(h, kSurge, w, 0.0).imag(), -1.0, 0.01);
  // Heave resonance of the box barge (added mass = displaced mass) at omega = sqrt(g / 2T).
  const double wn = std::sqrt(kGravity_mps2 / (2.0 * h.draught_m));
  EXPECT_GT(std::abs(closed_form_rao(h, kHeave, wn, 90.0)), std::abs(closed_form_rao(h, kHeave, 0.5 * wn, 90.0)));
}

TEST(Manoeuvring, HoldsTwelveKnotsAndTurns) {
  // Under way: from 12 kt on north, a 30 deg heading change settles within
  // 0.5 deg in 300 s with the rudder never beyond its limit; speed holds 12 kt
  // within 0.3 kt.
  ShipModel ship(frigate(), Sea::regular(0.0, 0.6, 0.0));
  ship.reset(0.0, 0.0, 0.0, 12.0 * kKnot);
  ship.set_command({12.0 * kKnot, 30.0 * kDeg});
  double max_rudder = 0.0;
  for (int i = 0; i < static_cast<int>(300.0 / 0.01); ++i) {
    ship.step(0.01);
    max_rudder = std::max(max_rudder, std::abs(ship.state().rudder_rad));
  }
  EXPECT_NEAR(ship.state().heading_rad / kDeg, 30.0, 0.5);
  EXPECT_NEAR(ship.state().u_mps / kKnot, 12.0, 0.3);
  EXPECT_LE(max_rudder, frigate().man.rudder_max_deg * kDeg + 1e-12);
  EXPECT_GT(ship.state().north_m, 1000.0);
}

TEST(Manoeuvring, AtAnchorStaysPut) {
  // At anchor (0 kt): no thrust, no drift of the low-frequency position in waves (first-order waves
  // have no mean force), the wave-frequency motion is there.
  SeaParams sp;
  SeaParams::from_sea_state(5, sp);
  ShipModel ship(frigate(), Sea(sp));
  ship.reset(0.0, 0.0, 0.0, 0.0);
  double heave_max = 0.0;
  for (int i = 0; i < static_cast<int>(120.0 / 0.02); ++i) {
    ship.step(0.02);
    heave_max = std::max(heave_max, std::abs(ship.state().wf[kHeave]));
  }
  EXPECT_EQ(ship.state().north_m, 0.0);
  EXPECT_EQ(ship.state().thrust_N, 0.0);
  EXPECT_GT(heave_max, 0.1);
}

TEST(Manoeuvring, AcceleratesFromRestWithinPropulsionLimits) {
  // From 0 to 12 kt: thrust rises at its rate limit and never exceeds its maximum; 12 kt reached.
  ShipModel ship(frigate(), Sea::regular(0.0, 0.6, 0.0));
  ship.reset(0.0, 0.0, 0.0, 0.0);
  ship.set_command({12.0 * kKnot, 0.0});
  double tmax = 0.0, prev = 0.0, rate = 0.0;
  for (int i = 0; i < static_cast<int>(600.0 / 0.01); ++i) {
    ship.step(0.01);
    tmax = std::max(tmax, ship.state().thrust_N);
    rate = std::max(rate, (ship.state().thrust_N - prev) / 0.01);
    prev = ship.state().thrust_N;
  }
  EXPECT_LE(tmax, frigate().man.thrust_max_N);
  EXPECT_LE(rate, frigate().man.thrust_rate_Nps * (1.0 + 1e-9));
  EXPECT_NEAR(ship.state().u_mps / kKnot, 12.0, 0.1);
}

namespace {
ShipModel make_ss5(std::uint64_t seed) {
  SeaParams sp;
  SeaParams::from_sea_state(5, sp);
  sp.toward_deg = 150.0;
  sp.seed = seed;
  ShipModel ship(frigate(), Sea(sp));
  ship.reset(0.0, 0.0, 0.0, 12.0 * kKnot);
  return ship;
}
}  // namespace

namespace {
bool eq(double x, double y) { return std::memcmp(&x, &y, sizeof x) == 0; }
bool eq(const Eigen::Vector3d& x, const Eigen::Vector3d& y) {
  return eq(x.x(), y.x()) && eq(x.y(), y.y()) && eq(x.z(), y.z());
}
bool same_bits(const ShipState& a, const ShipState& b) {
  bool ok = eq(a.t_s, b.t_s) && eq(a.north_m, b.north_m) && eq(a.east_m, b.east_m) &&
            eq(a.heading_rad, b.heading_rad) && eq(a.u_mps, b.u_mps) && eq(a.v_mps, b.v_mps) &&
            eq(a.r_radps, b.r_radps) && eq(a.rudder_rad, b.rudder_rad) && eq(a.thrust_N, b.thrust_N) &&
            eq(a.roll_rad, b.roll_rad) && eq(a.roll_rate_radps, b.roll_rate_radps) &&
            eq(a.wave_at_ship_m, b.wave_at_ship_m);
  for (int d = 0; d < kDofs; ++d)
    ok = ok && eq(a.wf[d], b.wf[d]) && eq(a.wf_rate[d], b.wf_rate[d]) && eq(a.wf_acc[d], b.wf_acc[d]);
  return ok;
}
bool same_bits(const hsim::common::DeckState& a, const hsim::common::DeckState& b) {
  return eq(a.spot_position_ned_m, b.spot_position_ned_m) && eq(a.spot_velocity_ned_mps, b.spot_velocity_ned_mps) &&
         eq(a.spot_acceleration_ned_mps2, b.spot_acceleration_ned_mps2) &&
         eq(a.omega_world_radps, b.omega_world_radps) && eq(a.q_world_deck.w(), b.q_world_deck.w()) &&
         eq(a.q_world_deck.x(), b.q_world_deck.x()) && eq(a.q_world_deck.y(), b.q_world_deck.y()) &&
         eq(a.q_world_deck.z(), b.q_world_deck.z());
}
}  // namespace

TEST(Determinism, SameSeedSameMotionBitForBit) {
  ShipModel a = make_ss5(7), b = make_ss5(7), c = make_ss5(8);
  bool differs_from_c = false;
  for (int i = 0; i < 20000; ++i) {
    a.step(kDt);
    b.step(kDt);
    c.step(kDt);
    const hsim::common::DeckState da = a.deck(), db = b.deck();
    ASSERT_TRUE(same_bits(a.state(), b.state())) << "step " << i;
    ASSERT_TRUE(same_bits(da, db)) << "step " << i;
    if (a.state().wf[kRoll] != c.state().wf[kRoll]) differs_from_c = true;
  }
  EXPECT_TRUE(differs_from_c);
}

namespace {
// The spot's velocity is the central difference of its position (to
// 1e-3 m/s) and its acceleration that of its velocity (5e-3 m/s^2) at every
// step: a jump in any of them would show as half the jump.
void expect_derivatives_consistent(const std::vector<hsim::common::DeckState>& d) {
  double worst_v = 0.0, worst_a = 0.0;
  for (std::size_t i = 1; i + 1 < d.size(); ++i) {
    const Eigen::Vector3d v = (d[i + 1].spot_position_ned_m - d[i - 1].spot_position_ned_m) / (2 * kDt);
    const Eigen::Vector3d a = (d[i + 1].spot_velocity_ned_mps - d[i - 1].spot_velocity_ned_mps) / (2 * kDt);
    worst_v = std::max(worst_v, (v - d[i].spot_velocity_ned_mps).norm());
    worst_a = std::max(worst_a, (a - d[i].spot_acceleration_ned_mps2).norm());
  }
  EXPECT_LT(worst_v, 1e-3);
  EXPECT_LT(worst_a, 5e-3);
}
}  // namespace

TEST(Deck, ContinuousAcrossWaveNodesAndConsistent) {
  // The wave sum is evaluated every 50 ms; between nodes the deck follows the
  // quintic through them. Check (1) position, velocity and acceleration have
  // no jumps: the change over one 2.6 ms step is bounded by the next
  // derivative's scale (|dv| <= |a| dt + 0.05 m/s^2 * dt ...), i.e. numerical
  // derivatives agree with the reported rates; (2) the spot velocity is the
  // derivative of its position (central difference, 1e-3 m/s) and the
  // acceleration that of the velocity (5e-3 m/s^2).
  ShipModel ship = make_ss5(3);
  std::vector<hsim::common::DeckState> d;
  for (int i = 0; i < static_cast<int>(60.0 / kDt); ++i) {
    ship.step(kDt);
    d.push_back(ship.deck());
  }
  expect_derivatives_consistent(d);
  // deck(t) between steps is continuous with the steps either side.
  const hsim::common::DeckState mid = ship.deck(ship.state().t_s - 0.5 * kDt);
  EXPECT_LT(
      (mid.spot_position_ned_m - 0.5 * (d[d.size() - 1].spot_position_ned_m + d[d.size() - 2].spot_position_ned_m))
          .norm(),
      1e-4);
}

TEST(Deck, AngularVelocityMatchesAttitudeRate) {
  // omega_world from the Euler-rate composition equals the rate of the
  // attitude quaternion (q(t+h) q(t-h)^-1 ~ exp(omega 2h)); 1e-4 rad/s.
  ShipModel ship = make_ss5(5);
  for (int i = 0; i < 2000; ++i) ship.step(kDt);
  const double t = ship.state().t_s, h = 1e-3;
  const hsim::common::DeckState dm = ship.deck(t - h), d0 = ship.deck(t), dp = ship.deck(t + h);
  const Eigen::AngleAxisd aa(dp.q_world_deck * dm.q_world_deck.conjugate());
  const Eigen::Vector3d w = aa.axis() * aa.angle() / (2 * h);
  EXPECT_LT((w - d0.omega_world_radps).norm(), 1e-4);
}

TEST(Step, AllocatesNothing) {
  // Zero allocation in step() and deck() (operator new counted; Eigen's
  // malloc guard on), over 20,000 steady-state steps including node
  // evaluations and coefficient refreshes during a turn.
  ShipModel ship = make_ss5(11);
  DeckMonitor monitor(frigate().monitor);
  for (int i = 0; i < 100; ++i) ship.step(kDt);
  ship.set_command({10.0 * kKnot, 20.0 * kDeg});
  {
    Eigen::internal::set_is_malloc_allowed(false);
    hsim::rt::alloc_counter::Scope scope;
    for (int i = 0; i < 20000; ++i) {
      ship.step(kDt);
      monitor.update(ship.deck(), kDt);
    }
    EXPECT_EQ(scope.allocations(), 0u);
    Eigen::internal::set_is_malloc_allowed(true);
  }
  EXPECT_GT(ship.nodes_evaluated(), 500u);  // 52 s at 0.1 s per node
}

namespace {
Sea sea_of(int sea_state, std::uint64_t seed) {
  SeaParams sp;
  SeaParams::from_sea_state(sea_state, sp);
  sp.toward_deg = 150.0;
  sp.seed = seed;
  return Sea(sp);
}
}  // namespace

TEST(SeaChange, UnchangedUntilTheFadeThenTheNewSeaItself) {
  // A ship that changes from SS5 to SS6 over 20 s moves exactly as one that
  // does not until the fade begins (the incoming coefficients are prepared
  // first, 1 s at the default refresh), then, once the fade is over, as a
  // ship that was in the new sea all along (heave, pitch, the wave at the
  // ship; the roll oscillator keeps its own memory and is not compared).
  ShipModel a = make_ss5(3), b = make_ss5(3);
  ShipModel c(frigate(), sea_of(6, 99));
  c.reset(0.0, 0.0, 0.0, 12.0 * kKnot);
  for (int i = 0; i < 2000; ++i) {
    a.step(kDt);
    b.step(kDt);
    c.step(kDt);
  }
  SeaComponents incoming(sea_of(6, 99)), another(sea_of(7, 5));
  EXPECT_EQ(b.sea_change_progress(), -1.0);
  ASSERT_TRUE(b.begin_sea_change(incoming, 20.0));
  EXPECT_FALSE(b.begin_sea_change(another, 20.0));  // one change at a time
  EXPECT_EQ(incoming.size(),
            static_cast<std::size_t>(b.incoming_sea_params().n_frequencies * b.incoming_sea_params().n_directions));
  EXPECT_DOUBLE_EQ(b.incoming_sea_params().hs_m, 5.0);
  const double t_begin = b.state().t_s;
  double fade_began = -1.0, fade_ended = -1.0;
  bool same_until_fade = true;
  for (int i = 0; i < static_cast<int>(30.0 / kDt); ++i) {
    a.step(kDt);
    b.step(kDt);
    c.step(kDt);
    const double p = b.sea_change_progress();
    if (fade_began < 0.0 && p > 0.0) fade_began = b.state().t_s;
    if (fade_began < 0.0 && !same_bits(a.state(), b.state())) same_until_fade = false;
    if (fade_ended < 0.0 && p < 0.0) fade_ended = b.state().t_s;
  }
  EXPECT_TRUE(same_until_fade);
  EXPECT_NEAR(fade_began - t_begin, 1.1, 0.11);  // 10 nodes of preparation, then the next node
  EXPECT_NEAR(fade_ended - fade_began, 20.0, 0.11);
  EXPECT_DOUBLE_EQ(b.sea_params().hs_m, 5.0);
  EXPECT_NEAR(b.state().wf[kHeave], c.state().wf[kHeave], 1e-9);
  EXPECT_NEAR(b.state().wf[kPitch], c.state().wf[kPitch], 1e-12);
  EXPECT_NEAR(b.state().wave_at_ship_m, c.state().wave_at_ship_m, 1e-9);
  EXPECT_GT(std::abs(b.state().wf[kHeave] - a.state().wf[kHeave]), 1e-3);
  // The set handed back is the model's spare, ready for the next change.
  EXPECT_EQ(incoming.size(), another.size());
  EXPECT_TRUE(b.begin_sea_change(another, 20.0));
}

TEST(SeaChange, DeckStaysContinuous) {
  // A big change (SS3 to SS7 in 10 s): the spot's velocity is the derivative
  // of its position and its acceleration that of its velocity throughout
  // (the same bounds as without a change: a jump in any of them would show
  // as a disagreement of half the jump at that step).
  ShipModel ship(frigate(), sea_of(3, 4));
  ship.reset(0.0, 0.0, 0.0, 12.0 * kKnot);
  double heave_rate_before = 0.0, heave_rate_after = 0.0;
  for (int i = 0; i < static_cast<int>(20.0 / kDt); ++i) {
    ship.step(kDt);
    heave_rate_before = std::max(heave_rate_before, std::abs(ship.state().wf_rate[kHeave]));
  }
  SeaComponents incoming(sea_of(7, 8));
  ASSERT_TRUE(ship.begin_sea_change(incoming, 10.0));
  std::vector<hsim::common::DeckState> d;
  for (int i = 0; i < static_cast<int>(32.0 / kDt); ++i) {
    ship.step(kDt);
    d.push_back(ship.deck());
    if (ship.sea_change_progress() < 0.0)
      heave_rate_after = std::max(heave_rate_after, std::abs(ship.state().wf_rate[kHeave]));
  }
  EXPECT_LT(ship.sea_change_progress(), 0.0);  // over
  expect_derivatives_consistent(d);
  std::printf("heave rate at most %.3f m/s in SS3 (20 s), %.3f m/s in SS7 (20 s after the fade)\n", heave_rate_before,
              heave_rate_after);
  EXPECT_GT(heave_rate_after, 3.0 * heave_rate_before);  // the sea did change
}

TEST(SeaChange, VarianceCarriedOverWithoutADip) {
  // Half-way through the fade every point of the surface is cos(pi/4) times
  // the old sea's elevation plus sin(pi/4) times the new one's; the two are
  // independent realisations, so the surface's variance is the mean of the
  // two seas' (a plain linear blend would give a quarter of their sum).
  // Sampled in space: 1600 points 60 m apart, the same points for all three.
  ShipModel ship(frigate(), sea_of(3, 4));
  ship.reset(0.0, 0.0, 0.0, 0.0);
  const Sea old = sea_of(3, 4), next = sea_of(6, 8);
  SeaComponents incoming(next);
  ASSERT_TRUE(ship.begin_sea_change(incoming, 60.0));
  while (!(ship.sea_change_progress() > 0.0)) ship.step(kDt);
  const double t_mid = ship.state().t_s + (0.5 - ship.sea_change_progress()) * 60.0;
  double m = 0.0, m2 = 0.0, o2 = 0.0, n2 = 0.0, o = 0.0, n = 0.0, worst = 0.0;
  int count = 0;
  for (int i = 0; i < 40; ++i) {
    for (int j = 0; j < 40; ++j) {
      const double x = 60.0 * i, y = 60.0 * j;
      const double z = ship.wave_elevation_m(x, y, t_mid);
      const double zo = old.elevation_m(x, y, t_mid), zn = next.elevation_m(x, y, t_mid);
      worst = std::max(worst, std::abs(z - std::sqrt(0.5) * (zo + zn)));
      m += z;
      m2 += z * z;
      o += zo;
      o2 += zo * zo;
      n += zn;
      n2 += zn * zn;
      ++count;
    }
  }
  const auto var = [count](double s, double s2) { return s2 / count - (s / count) * (s / count); };
  EXPECT_LT(worst, 1e-9);
  const double ratio = var(m, m2) / (0.5 * (var(o, o2) + var(n, n2)));
  std::printf("half-way: variance %.3f m^2, the two seas' %.3f and %.3f (ratio to their mean %.3f)\n", var(m, m2),
              var(o, o2), var(n, n2), ratio);
  EXPECT_NEAR(ratio, 1.0, 0.1);
}

TEST(SeaChange, AllocatesNothing) {
  // begin_sea_change swaps storage; the preparation and the fade (two sums
  // per node) allocate nothing either.
  ShipModel ship = make_ss5(11);
  for (int i = 0; i < 100; ++i) ship.step(kDt);
  SeaComponents incoming(sea_of(7, 3));
  Eigen::internal::set_is_malloc_allowed(false);
  {
    hsim::rt::alloc_counter::Scope scope;
    EXPECT_TRUE(ship.begin_sea_change(incoming, 5.0));
    for (int i = 0; i < static_cast<int>(8.0 / kDt); ++i) ship.step(kDt);
    EXPECT_EQ(scope.allocations(), 0u);
  }
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_LT(ship.sea_change_progress(), 0.0);
}

TEST(SeaChange, RefusedForAnotherSizeOrABadDuration) {
  ShipModel ship = make_ss5(11);
  SeaParams small;
  SeaParams::from_sea_state(6, small);
  small.n_frequencies = 10;
  SeaComponents wrong_size{Sea(small)}, right(sea_of(6, 1));
  EXPECT_FALSE(ship.begin_sea_change(wrong_size, 10.0));
  EXPECT_FALSE(ship.begin_sea_change(right, 0.0));
  EXPECT_FALSE(ship.begin_sea_change(right, std::nan("")));
  EXPECT_EQ(ship.sea_change_progress(), -1.0);
  EXPECT_TRUE(ship.begin_sea_change(right, 10.0));
}

TEST(Step, NonFiniteBecomesStatus) {
  ShipModel ship = make_ss5(1);
  EXPECT_EQ(ship.step(std::nan("")), ShipStatus::kNonFinite);
  EXPECT_STREQ(ship.status_quantity(), "dt_s");
}

TEST(Params, DefaultFrigateIsValid) {
  EXPECT_FALSE(frigate().validate());
  Params p = frigate();
  p.hull.gm_transverse_m = -1.0;
  ASSERT_TRUE(p.validate());
  EXPECT_NE(p.validate()->text().find("gm_transverse_m"), std::string::npos);
}
