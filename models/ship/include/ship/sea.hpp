#pragma once
// The sea: point spectra, directional spreading, the pinned sea-state table,
// and a seeded realisation as a sum of regular components.
//
// Conventions. World NED (x north, y east, z down), origin on the mean
// surface. A component travels *toward* direction mu (from north, positive
// toward east). Its elevation (positive up) at world point (x, y) and time t:
//
//   zeta(x, y, t) = a cos(omega t - k (x cos mu + y sin mu) + eps)
//
// so the phase follows from the position: a ship that changes speed or
// heading sees a continuous wave (no re-phasing). Deep water: k = omega^2 / g.
#include <cstdint>
#include <string_view>
#include <vector>

#include "common/frames.hpp"
#include "common/param_error.hpp"

namespace hsim::ship {

inline constexpr double kGravity_mps2 = 9.80665;
inline constexpr double kSeawaterDensity_kgpm3 = 1025.0;

enum class SpectrumKind {
  kJonswap,           // Hasselmann et al. 1973, configurable peak enhancement gamma
  kPiersonMoskowitz,  // modified two-parameter PM (ITTC 1978 / Bretschneider) in (Hs, Tp)
};

// One line of the pinned sea-state table: Bales, S.L. (1983), "Designing
// ships to the natural environment", Naval Engineers Journal 95(2), open-ocean
// annual sea-state occurrences, North Atlantic (as reproduced in Lee & Bales
// 1984 and STANAG 4154): significant wave height range and mean, modal
// (peak) period range (5-95 percentile) and most probable modal period.
struct SeaStateRow {
  int number;
  double hs_min_m, hs_max_m, hs_mean_m;
  double tp_min_s, tp_max_s, tp_most_probable_s;
};
// Sea states 2..8 (0-1 has no period in the table). nullptr if not listed.
const SeaStateRow* bales_north_atlantic(int sea_state) noexcept;
// The sea state whose table Hs (mean) and most probable period these are
// (SeaParams::from_sea_state's), 0 if none.
int bales_sea_state_of(double hs_m, double tp_s) noexcept;

// S(omega) [m^2 s / rad] for significant wave height hs_m and peak period tp_s.
// JONSWAP uses sigma = 0.07 below the peak and 0.09 above; its level is
// normalised numerically so that m0 = Hs^2 / 16 for every gamma (the usual
// closed-form factor 1 - 0.287 ln(gamma) of Goda is within about 1%; the
// numerical one is exact to the quadrature).
double spectrum_density(SpectrumKind kind, double hs_m, double tp_s, double gamma, double omega_radps) noexcept;
// The JONSWAP level factor C(gamma) such that S_J = C * S_PM * gamma^r has m0 = Hs^2/16.
double jonswap_normalisation(double gamma) noexcept;

// cos^(2s) spreading about the mean direction, on |theta - theta0| < pi/2:
// D(theta) = C(s) cos^(2s)(theta - theta0), C(s) = Gamma(s+1) / (sqrt(pi) Gamma(s+1/2)),
// which integrates to 1 over the half plane (Fossen 2011, Handbook of Marine
// Craft Hydrodynamics and Motion Control, section 8.2.5; ITTC). s = 1 gives
// 2/pi cos^2. s = 0 disables spreading (long-crested sea).
double spreading_density(double s, double dtheta_rad) noexcept;

struct SeaParams {
  SpectrumKind spectrum = SpectrumKind::kJonswap;
  double hs_m = 3.25;        // Bales SS5 mean
  double tp_s = 9.7;         // Bales SS5 most probable modal period
  double gamma = 3.3;        // JONSWAP peak enhancement (mean North Sea value)
  double toward_deg = 0.0;   // mean direction the waves travel toward, NED from north
  double spreading_s = 1.0;  // cos^(2s) exponent; 0 = long-crested
  int n_frequencies = 100;
  int n_directions = 24;             // forced to 1 when spreading_s == 0
  double omega_min_over_peak = 0.5;  // frequency band [lo, hi] * omega_p
  double omega_max_over_peak = 5.0;
  std::uint64_t seed = 1;

  // Hs = table mean and Tp = most probable modal period for the sea state.
  // Returns false if the number is not in the table.
  static bool from_sea_state(int sea_state, SeaParams& out) noexcept;
  // Empty if valid, else a message naming the field.
  common::Validation validate() const;
};

// The realisation: N = n_frequencies * n_directions regular components, each
// with its own frequency drawn uniformly inside its frequency bin (so the
// record has no repetition period inside a run), its own direction drawn
// uniformly inside its direction bin (stratified), and a uniform random
// phase. Amplitude a = sqrt(2 E w), E the frequency bin's energy (Simpson's
// rule over the bin), w the spreading at the component's direction,
// normalised over the row so that the row carries exactly E.
class Sea {
 public:
  Sea() = default;
  explicit Sea(const SeaParams& p);
  // A single regular wave (for tests and calibration): amplitude, frequency,
  // direction toward, phase.
  static Sea regular(double amplitude_m, double omega_radps, double toward_deg, double phase_rad = 0.0);

  const SeaParams& params() const noexcept { return params_; }
  std::size_t size() const noexcept { return omega_.size(); }
  double omega(std::size_t i) const noexcept { return omega_[i]; }
  double wavenumber(std::size_t i) const noexcept { return k_[i]; }
  double amplitude(std::size_t i) const noexcept { return amp_[i]; }
  double phase(std::size_t i) const noexcept { return eps_[i]; }
  double cos_mu(std::size_t i) const noexcept { return cmu_[i]; }
  double sin_mu(std::size_t i) const noexcept { return smu_[i]; }
  double toward_rad(std::size_t i) const noexcept { return mu_[i]; }
  // Variance represented by the components: sum a^2 / 2 (m^2).
  double variance_m2() const noexcept;

  // Elevation (up positive) at a world point; cost O(N) (one sincos per component).
  double elevation_m(double x_north_m, double y_east_m, double t_s) const noexcept;

  struct Kinematics {
    double elevation_m = 0.0;                                   // up
    double elevation_rate_mps = 0.0;                            // up
    frames::Vec3 velocity_ned_mps = frames::Vec3::Zero();       // water particle velocity
    frames::Vec3 acceleration_ned_mps2 = frames::Vec3::Zero();  // local acceleration d/dt at the point
  };
  // Linear (Airy) deep-water kinematics at a world point with depth z_down_m
  // (> 0 below the mean surface; values above the surface use z = 0, i.e.
  // constant extrapolation, Wheeler-like stretching is not applied).
  Kinematics kinematics(const frames::Vec3& p_ned_m, double t_s) const noexcept;

 private:
  SeaParams params_{};
  std::vector<double> omega_, k_, amp_, eps_, mu_, cmu_, smu_;
};

// The elevation at one fixed point sampled at a fixed interval, by rotating
// each component's phasor (one complex multiply per component and sample
// instead of a sincos), re-anchored with exact sincos every 4096 samples so
// rounding does not accumulate. For long statistical records.
class FixedPointRecorder {
 public:
  FixedPointRecorder(const Sea& sea, double x_north_m, double y_east_m, double t0_s, double dt_s);
  double next() noexcept;  // elevation at t0 + n dt, n = 0, 1, ...
 private:
  void anchor() noexcept;
  const Sea* sea_;
  double x_, y_, t0_, dt_;
  std::uint64_t n_ = 0;
  std::vector<double> re_, im_, rot_re_, rot_im_;
};

// Spectral moment m_n = integral omega^n S(omega) domega over [lo, hi] (Simpson, 20000 panels).
double spectral_moment(SpectrumKind kind, double hs_m, double tp_s, double gamma, int n, double lo_radps,
                       double hi_radps) noexcept;

}  // namespace hsim::ship
