#include "viewer/sea_surface.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>

namespace hsim::viewer {

ship::SeaParams sea_params(const hal::VisualSceneSea& s) noexcept {
  ship::SeaParams p;
  p.spectrum = s.spectrum == hal::SceneSpectrum::kPiersonMoskowitz ? ship::SpectrumKind::kPiersonMoskowitz
                                                                   : ship::SpectrumKind::kJonswap;
  p.hs_m = s.hs_m;
  p.tp_s = s.tp_s;
  p.gamma = s.gamma;
  p.toward_deg = s.toward_deg;
  p.spreading_s = s.spreading_s;
  p.n_frequencies = static_cast<int>(s.n_frequencies);
  p.n_directions = static_cast<int>(s.n_directions);
  p.omega_min_over_peak = s.omega_min_over_peak;
  p.omega_max_over_peak = s.omega_max_over_peak;
  p.seed = s.seed;
  return p;
}

void SeaSurface::set(const hal::VisualSceneSea& s, std::size_t components) {
  idx_.clear();
  fraction_ = 1.0;
  sea_ = ship::Sea();
  if (s.spectrum == hal::SceneSpectrum::kCalm || !(s.hs_m > 0.0)) return;
  const ship::SeaParams p = sea_params(s);
  if (p.validate()) return;  // a sea the ship model would refuse: drawn calm
  sea_ = ship::Sea(p);
  std::vector<std::size_t> all(sea_.size());
  std::iota(all.begin(), all.end(), std::size_t{0});
  std::stable_sort(all.begin(), all.end(),
                   [&](std::size_t a, std::size_t b) { return sea_.amplitude(a) > sea_.amplitude(b); });
  all.resize(std::min({all.size(), components, kMaxComponents}));
  idx_ = std::move(all);
  double drawn = 0.0;
  for (std::size_t i : idx_) drawn += 0.5 * sea_.amplitude(i) * sea_.amplitude(i);
  const double total = sea_.variance_m2();
  fraction_ = total > 0.0 ? drawn / total : 1.0;
}

double SeaSurface::elevation_m(double n, double e, double t) const noexcept {
  double z = 0.0;
  for (std::size_t i : idx_) {
    const double k = sea_.wavenumber(i);
    z +=
        sea_.amplitude(i) * std::cos(sea_.omega(i) * t - k * (n * sea_.cos_mu(i) + e * sea_.sin_mu(i)) + sea_.phase(i));
  }
  return z;
}

void SeaSurface::uniforms(double t, double on, double oe, Uniforms& out) const noexcept {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  out.count = static_cast<int>(idx_.size());
  for (std::size_t j = 0; j < idx_.size(); ++j) {
    const std::size_t i = idx_[j];
    const double k = sea_.wavenumber(i);
    const double kn = k * sea_.cos_mu(i), ke = k * sea_.sin_mu(i);
    double ph = std::fmod(sea_.omega(i) * t + sea_.phase(i) - kn * on - ke * oe, kTwoPi);
    if (ph >= std::numbers::pi) ph -= kTwoPi;
    if (ph < -std::numbers::pi) ph += kTwoPi;
    out.k_north[j] = static_cast<float>(kn);
    out.k_east[j] = static_cast<float>(ke);
    out.amplitude[j] = static_cast<float>(sea_.amplitude(i));
    out.phase[j] = static_cast<float>(ph);
  }
}

}  // namespace hsim::viewer
