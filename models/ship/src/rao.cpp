#include "ship/rao.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <string>

#include "ship/sea.hpp"

namespace hsim::ship {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr Complex kI{0.0, 1.0};

// sin(x)/x, even.
double sinc(double x) noexcept { return std::abs(x) < 1e-6 ? 1.0 - x * x / 6.0 : std::sin(x) / x; }
// Best-fit slope of a unit wave over a length l seen with wavenumber component kk:
// (12 / l^3) * integral x e^{-i kk x} dx = -i * 24 / (kk^2 l^3) (sin a - a cos a), a = kk l / 2.
// Returns the real factor s such that slope = -i * s; s -> kk as kk -> 0 (odd in kk).
double slope_factor(double kk, double l) noexcept {
  const double a = 0.5 * kk * l;
  if (std::abs(a) < 1e-3) return kk * (1.0 - a * a / 10.0);
  return 24.0 / (kk * kk * l * l * l) * (std::sin(a) - a * std::cos(a));
}
// Mean of e^{-k z} over 0 <= z <= T.
double depth_mean(double k, double t) noexcept {
  const double x = k * t;
  return x < 1e-6 ? 1.0 - 0.5 * x : (1.0 - std::exp(-x)) / x;
}

}  // namespace

Complex closed_form_rao(const HullParticulars& h, int dof, double omega, double heading_deg) noexcept {
  if (!(omega > 0.0)) return dof == kHeave ? Complex{-1.0, 0.0} : Complex{};
  const double beta = heading_deg * kPi / 180.0;
  const double k = omega * omega / kGravity_mps2;
  const double kx = k * std::cos(beta);  // component along the ship (signed)
  const double ky = k * std::sin(beta);  // toward starboard
  const double L = h.length_pp_m, T = h.draught_m, B = h.block_coefficient * h.beam_m;
  switch (dof) {
    case kHeave:
    case kPitch: {
      // Jensen, Mansour & Olsen (2004), zero speed (alpha = 1): wave damping
      // amplitude ratio A, excitation f (Froude-Krylov 1 - kT plus the
      // damping-related diffraction term), Smith factor kappa, dynamic factor
      // eta with added mass = displaced mass (natural frequency sqrt(g / 2T)).
      const double A = 2.0 * std::sin(0.5 * k * B) * std::exp(-k * T);
      const double damp = A * A / (k * B);
      const Complex f{1.0 - k * T, damp};
      const double kappa = std::exp(-std::abs(kx) * T);
      const Complex eta = 1.0 / Complex{1.0 - 2.0 * k * T, damp};
      if (dof == kHeave) return -(kappa * f * sinc(0.5 * kx * L) * eta);  // FRD heave is down
      return -kI * (kappa * f * slope_factor(kx, L) * eta);               // bow up
    }
    case kSurge:
      // Horizontal particle displacement along the waves is -i a (in phase
      // quadrature with the elevation), projected on x and averaged over the hull.
      return -kI * std::cos(beta) * depth_mean(k, T) * sinc(0.5 * kx * L) * sinc(0.5 * ky * h.beam_m);
    case kSway: return -kI * std::sin(beta) * depth_mean(k, T) * sinc(0.5 * kx * L) * sinc(0.5 * ky * h.beam_m);
    case kYaw:
      // Best-fit slope along the hull of the lateral particle displacement.
      return Complex{-std::sin(beta) * depth_mean(k, T) * slope_factor(kx, L) * sinc(0.5 * ky * h.beam_m), 0.0};
    default: return {};
  }
}

Complex roll_excitation(const HullParticulars& h, double omega, double heading_deg) noexcept {
  if (!(omega > 0.0)) return {};
  const double beta = heading_deg * kPi / 180.0;
  const double k = omega * omega / kGravity_mps2;
  const double kx = k * std::cos(beta), ky = k * std::sin(beta);
  // Transverse slope of the best-fit plane: -i * slope_factor(ky, B); the
  // ship heels to align with it, starboard up when the surface rises to
  // starboard, so FRD roll = -slope.
  return kI * slope_factor(ky, h.beam_m) * depth_mean(k, h.draught_m) * sinc(0.5 * kx * h.length_pp_m);
}

double RollOscillator::natural_period_s() const noexcept {
  return 2.0 * kPi * std::sqrt(inertia_kgm2 / stiffness_Nmprad);
}
double RollOscillator::damping_ratio() const noexcept {
  return damping_Nmsprad / (2.0 * std::sqrt(stiffness_Nmprad * inertia_kgm2));
}
Complex RollOscillator::response(double we) const noexcept {
  return stiffness_Nmprad / Complex{stiffness_Nmprad - inertia_kgm2 * we * we, damping_Nmsprad * we};
}

Complex RaoTable::at(int dof, double omega, double heading) const noexcept {
  const std::size_t nw = omega_radps.size(), nh = heading_deg.size();
  if (nw == 0 || nh == 0) return {};
  double b = std::fmod(heading, 360.0);
  if (b < 0.0) b += 360.0;
  double sign = 1.0;
  if (half_plane() && b > 180.0) {
    b = 360.0 - b;
    if (dof == kSway || dof == kRoll || dof == kYaw) sign = -1.0;
  }
  // Frequency bracket.
  if (omega > omega_radps.back()) return {};
  std::size_t iw = 0;
  double fw = 0.0;
  if (omega > omega_radps.front()) {
    iw = static_cast<std::size_t>(std::upper_bound(omega_radps.begin(), omega_radps.end(), omega) -
                                  omega_radps.begin()) -
         1;
    if (iw >= nw - 1) {
      iw = nw - 2;
      fw = 1.0;
    } else {
      fw = (omega - omega_radps[iw]) / (omega_radps[iw + 1] - omega_radps[iw]);
    }
  }
  if (nw == 1) fw = 0.0;
  // Heading bracket: periodic for full-circle tables, clamped for half-plane ones.
  std::size_t ih0 = 0, ih1 = 0;
  double fh = 0.0;
  if (nh > 1) {
    if (b <= heading_deg.front() || b >= heading_deg.back()) {
      if (half_plane()) {
        ih0 = ih1 = b <= heading_deg.front() ? 0 : nh - 1;
      } else {
        ih0 = nh - 1;
        ih1 = 0;
        const double span = heading_deg.front() + 360.0 - heading_deg.back();
        double d = b - heading_deg.back();
        if (d < 0.0) d += 360.0;
        fh = span > 0.0 ? d / span : 0.0;
      }
    } else {
      ih0 =
          static_cast<std::size_t>(std::upper_bound(heading_deg.begin(), heading_deg.end(), b) - heading_deg.begin()) -
          1;
      ih1 = ih0 + 1;
      fh = (b - heading_deg[ih0]) / (heading_deg[ih1] - heading_deg[ih0]);
    }
  }
  const std::vector<Complex>& v = value[static_cast<std::size_t>(dof)];
  const std::size_t iw1 = nw > 1 ? iw + 1 : iw;
  const Complex v00 = v[iw * nh + ih0], v01 = v[iw * nh + ih1], v10 = v[iw1 * nh + ih0], v11 = v[iw1 * nh + ih1];
  const Complex r = (1.0 - fw) * ((1.0 - fh) * v00 + fh * v01) + fw * ((1.0 - fh) * v10 + fh * v11);
  return sign * r;
}

common::Validation RaoTable::validate() const {
  using common::ParamError;
  if (omega_radps.empty()) return ParamError{"omega_radps", "no frequencies"};
  if (heading_deg.empty()) return ParamError{"heading_deg", "no headings"};
  for (std::size_t i = 0; i < omega_radps.size(); ++i) {
    if (!(omega_radps[i] > 0.0) || !std::isfinite(omega_radps[i]))
      return ParamError{"omega_radps", "frequency " + std::to_string(omega_radps[i]) + " must be > 0"};
    if (i > 0 && !(omega_radps[i] > omega_radps[i - 1]))
      return ParamError{"omega_radps", "frequencies must be strictly ascending"};
  }
  for (std::size_t i = 0; i < heading_deg.size(); ++i) {
    if (!(heading_deg[i] >= 0.0 && heading_deg[i] < 360.0))
      return ParamError{"heading_deg", "heading " + std::to_string(heading_deg[i]) + " must be in [0, 360)"};
    if (i > 0 && !(heading_deg[i] > heading_deg[i - 1]))
      return ParamError{"heading_deg", "headings must be strictly ascending"};
  }
  for (int d = 0; d < kDofs; ++d) {
    const auto& v = value[static_cast<std::size_t>(d)];
    if (v.size() != omega_radps.size() * heading_deg.size())
      return ParamError{kDofNames[d], std::to_string(v.size()) + " values, expected " +
                                          std::to_string(omega_radps.size() * heading_deg.size())};
    for (const Complex& c : v)
      if (!std::isfinite(c.real()) || !std::isfinite(c.imag())) return ParamError{kDofNames[d], "non-finite value"};
  }
  return {};
}

RaoTable make_closed_form_table(const HullParticulars& h, const RollOscillator& roll, const std::vector<double>& omega,
                                const std::vector<double>& heading) {
  RaoTable t;
  t.omega_radps = omega;
  t.heading_deg = heading;
  for (int d = 0; d < kDofs; ++d) t.value[static_cast<std::size_t>(d)].resize(omega.size() * heading.size());
  for (std::size_t i = 0; i < omega.size(); ++i) {
    for (std::size_t j = 0; j < heading.size(); ++j) {
      const std::size_t idx = i * heading.size() + j;
      for (int d = 0; d < kDofs; ++d) {
        t.value[static_cast<std::size_t>(d)][idx] =
            d == kRoll ? roll_excitation(h, omega[i], heading[j]) * roll.response(omega[i])
                       : closed_form_rao(h, d, omega[i], heading[j]);
      }
    }
  }
  return t;
}

}  // namespace hsim::ship
