// Blade dynamics against the closed forms of articulated-rotor theory
// (Johnson 1980, Helicopter Theory, ch. 9; Padfield 2007, ch. 3). The rotor
// runs in wind-tunnel mode (fuselage and rotor speed held) at zero pitch, so
// the blades sit at zero flap and lag and a small perturbation decays
// freely. The perturbation is reactionless (blade k displaced by
// A cos(2 * 2 pi k / 5)): it produces no net thrust or first-harmonic hub
// moment, so the dynamic inflow does not see it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "heli_test_support.hpp"

namespace hsim::heli {
namespace {

constexpr double kPi = 3.14159265358979323846;

Params test_rotor(double e_over_r) {
  Params p = test::aw101();
  MainRotor& m = p.main_rotor;
  m.hinge_offset_m = e_over_r * m.radius_m;
  m.root_cutout_m = m.hinge_offset_m;  // lift from the hinge out, as the closed forms assume
  m.tip_loss_factor = 1.0;
  m.induced_power_factor = 1.0;
  m.drag_increment = 0.0;
  m.twist_rad = 0.0;
  m.stations = 20;
  m.lag_damper_Nmsprad = 0.0;
  const double span = m.radius_m - m.hinge_offset_m;  // uniform blade from the hinge
  m.blade_first_moment_kgm = m.blade_mass_kg * span / 2.0;
  m.blade_flap_inertia_kgm2 = m.blade_mass_kg * span * span / 3.0;
  return p;
}

struct Decay {
  double omega_d_radps = 0.0;  // damped angular frequency
  double sigma_ps = 0.0;       // decay rate (1/s)
};

// Frees blade 0's perturbation history (perturbed minus reference run) and
// fits frequency (zero crossings) and decay rate (successive peaks).
Decay measure(const Model& model, bool lag, double altitude_m, double seconds) {
  Inputs in;
  in.env.altitude_m = altitude_m;
  const double dt = model.nominal_dt_s();
  State ref = model.initial_state(Vec3(0, 0, -altitude_m), Vec3::Zero(), 0.0);
  for (int k = 0; k < kMaxBlades; ++k) ref.rotor.flap_rad[static_cast<std::size_t>(k)] = 0.0;
  ref.rotor.inflow = {0.0, 0.0, 0.0};
  State pert = ref;
  const int nb = model.params().main_rotor.blade_count;
  for (int k = 0; k < nb; ++k) {
    const double d = 0.02 * std::cos(2.0 * 2.0 * kPi * k / nb);
    (lag ? pert.rotor.lag_rad : pert.rotor.flap_rad)[static_cast<std::size_t>(k)] += d;
  }
  std::vector<double> t, x;
  const int n = static_cast<int>(seconds / dt);
  for (int i = 0; i < n; ++i) {
    EXPECT_EQ(model.step_captive(ref, in, dt, nullptr), Status::ok);
    EXPECT_EQ(model.step_captive(pert, in, dt, nullptr), Status::ok);
    t.push_back(pert.time_s);
    x.push_back(lag ? pert.rotor.lag_rad[0] - ref.rotor.lag_rad[0] : pert.rotor.flap_rad[0] - ref.rotor.flap_rad[0]);
  }
  std::vector<double> up, peaks_t, peaks_v;
  for (std::size_t i = 1; i + 1 < x.size(); ++i) {
    if (x[i - 1] < 0.0 && x[i] >= 0.0) up.push_back(t[i - 1] + (t[i] - t[i - 1]) * (-x[i - 1]) / (x[i] - x[i - 1]));
    if (x[i] > x[i - 1] && x[i] >= x[i + 1] && x[i] > 0.0) {
      peaks_t.push_back(t[i]);
      peaks_v.push_back(x[i]);
    }
  }
  Decay d;
  if (up.size() >= 2) d.omega_d_radps = 2.0 * kPi * static_cast<double>(up.size() - 1) / (up.back() - up.front());
  if (peaks_v.size() >= 2) d.sigma_ps = std::log(peaks_v.front() / peaks_v.back()) / (peaks_t.back() - peaks_t.front());
  return d;
}

TEST(BladeDynamics, FlapFrequencyMatchesHingeOffsetClosedForm) {
  // nu_beta^2 = 1 + 1.5 e / (1 - e) for a uniform blade without spring
  // (Johnson 1980, eq. 9.40); tolerance 0.01 on nu^2 (per rev^2). Thin air
  // (20 km) keeps the aerodynamic damping small; the damped frequency is
  // corrected with the measured decay rate: omega_n^2 = omega_d^2 + sigma^2.
  for (double e : {0.04, 0.10}) {
    const Model model(test_rotor(e));
    const double omega = model.params().main_rotor.omega_nominal_radps;
    const Decay d = measure(model, false, 20000.0, 2.0);
    const double nu2 = (d.omega_d_radps * d.omega_d_radps + d.sigma_ps * d.sigma_ps) / (omega * omega);
    EXPECT_NEAR(nu2, 1.0 + 1.5 * e / (1.0 - e), 0.01) << "e/R = " << e;
    std::printf("flap e/R %.2f: nu_beta^2 %.4f (closed form %.4f)\n", e, nu2, 1.0 + 1.5 * e / (1.0 - e));
  }
}

TEST(BladeDynamics, FlapTimeConstantIsSixteenOverGammaOmega) {
  // Hover flap-mode time constant tau = 16 / (gamma Omega) (Johnson 1980,
  // section 9.2), within 10 %. Sea level; e = 0.01 R (the closed form is for
  // a central hinge: at 0.01 R the aerodynamic damping integral is 2.7 %
  // lower, well inside the tolerance); gamma from the section lift slope.
  const Model model(test_rotor(0.01));
  const double omega = model.params().main_rotor.omega_nominal_radps;
  const double tau_closed = 16.0 / (model.lock_number(1.225) * omega);
  const Decay d = measure(model, false, 0.0, 1.0);
  ASSERT_GT(d.sigma_ps, 0.0);
  EXPECT_NEAR(1.0 / d.sigma_ps, tau_closed, 0.10 * tau_closed);
  std::printf("flap time constant %.4f s (16/(gamma Omega) %.4f s, gamma %.2f)\n", 1.0 / d.sigma_ps, tau_closed,
              model.lock_number(1.225));
}

TEST(BladeDynamics, LagFrequencyAndDamperDamping) {
  // nu_zeta^2 = 1.5 e / (1 - e) (Johnson 1980, eq. 9.62), uniform blade, no
  // spring, within 5 %; a linear damper C gives the damping ratio
  // zeta = C / (2 I_b nu_zeta Omega), within 10 %. Thin air (20 km).
  const double e = 0.10;
  Params p = test_rotor(e);
  const Model free_lag(p);
  const double omega = p.main_rotor.omega_nominal_radps;
  const double nu2 = 1.5 * e / (1.0 - e);
  const Decay d0 = measure(free_lag, true, 20000.0, 6.0);
  const double nu2_meas = (d0.omega_d_radps * d0.omega_d_radps + d0.sigma_ps * d0.sigma_ps) / (omega * omega);
  EXPECT_NEAR(nu2_meas, nu2, 0.05 * nu2);

  const double zeta = 0.2;
  p.main_rotor.lag_damper_Nmsprad = 2.0 * zeta * p.main_rotor.blade_flap_inertia_kgm2 * std::sqrt(nu2) * omega;
  const Model damped(p);
  const Decay d1 = measure(damped, true, 20000.0, 3.0);
  const double wn = std::sqrt(d1.omega_d_radps * d1.omega_d_radps + d1.sigma_ps * d1.sigma_ps);
  EXPECT_NEAR(d1.sigma_ps / wn, zeta, 0.1 * zeta);
  std::printf("lag e/R %.2f: nu_zeta^2 %.4f (closed form %.4f), damper zeta %.3f (closed form %.3f)\n", e, nu2_meas,
              nu2, d1.sigma_ps / wn, zeta);
}

}  // namespace
}  // namespace hsim::heli
