#include "ship/sea.hpp"

#include <cmath>
#include <numbers>

#include "rng.hpp"

namespace hsim::ship {
namespace {

constexpr double kPi = std::numbers::pi;

constexpr SeaStateRow kBales[] = {
    {2, 0.10, 0.50, 0.30, 3.3, 12.8, 7.5},     {3, 0.50, 1.25, 0.88, 5.0, 14.8, 7.5},
    {4, 1.25, 2.50, 1.88, 6.1, 15.2, 8.8},     {5, 2.50, 4.00, 3.25, 8.3, 15.5, 9.7},
    {6, 4.00, 6.00, 5.00, 9.8, 16.2, 12.4},    {7, 6.00, 9.00, 7.50, 11.8, 18.5, 15.0},
    {8, 9.00, 14.00, 11.50, 14.2, 18.6, 16.4},
};

// Modified PM in (Hs, omega_p): S = 5/16 Hs^2 wp^4 / w^5 exp(-5/4 (wp/w)^4);
// its m0 is Hs^2/16 exactly.
double pm_density(double hs_m, double wp, double w) noexcept {
  if (w <= 0.0) return 0.0;
  const double r = wp / w;
  const double r4 = r * r * r * r;
  return 5.0 / 16.0 * hs_m * hs_m * r4 / w * std::exp(-1.25 * r4);
}

double peak_factor(double gamma, double wp, double w) noexcept {
  const double sigma = w <= wp ? 0.07 : 0.09;
  const double d = (w - wp) / (sigma * wp);
  return std::pow(gamma, std::exp(-0.5 * d * d));
}

double density_with(SpectrumKind kind, double hs_m, double wp, double gamma, double c, double w) noexcept {
  const double s = pm_density(hs_m, wp, w);
  return kind == SpectrumKind::kJonswap ? c * s * peak_factor(gamma, wp, w) : s;
}

template <class F>
double simpson(F&& f, double a, double b, int panels) noexcept {
  if (panels % 2 != 0) ++panels;
  const double h = (b - a) / panels;
  double sum = f(a) + f(b);
  for (int i = 1; i < panels; ++i) sum += (i % 2 != 0 ? 4.0 : 2.0) * f(a + h * i);
  return sum * h / 3.0;
}

}  // namespace

const SeaStateRow* bales_north_atlantic(int sea_state) noexcept {
  for (const SeaStateRow& r : kBales)
    if (r.number == sea_state) return &r;
  return nullptr;
}

int bales_sea_state_of(double hs_m, double tp_s) noexcept {
  for (const SeaStateRow& r : kBales)
    if (r.hs_mean_m == hs_m && r.tp_most_probable_s == tp_s) return r.number;
  return 0;
}

double jonswap_normalisation(double gamma) noexcept {
  // In x = w / wp with Hs = 4 (so m0_PM = 1): C = 1 / integral S_PM(x) gamma^r(x) dx.
  // The integrand is negligible below x = 0.3 (exp(-154)) and the tail above
  // x = 30 holds 5/16*16/4 * 30^-4 ~ 1e-6 of m0, added in closed form.
  thread_local double cached_gamma = -1.0, cached_c = 1.0;
  if (gamma == cached_gamma) return cached_c;
  const double core =
      simpson([&](double x) { return pm_density(4.0, 1.0, x) * peak_factor(gamma, 1.0, x); }, 0.3, 30.0, 60000);
  const double tail = 5.0 / 16.0 * 16.0 / 4.0 / std::pow(30.0, 4.0);  // integral of 5 x^-5 above 30 (exp -> 1)
  cached_gamma = gamma;
  cached_c = 1.0 / (core + tail);
  return cached_c;
}

double spectrum_density(SpectrumKind kind, double hs_m, double tp_s, double gamma, double omega_radps) noexcept {
  const double wp = 2.0 * kPi / tp_s;
  const double c = kind == SpectrumKind::kJonswap ? jonswap_normalisation(gamma) : 1.0;
  return density_with(kind, hs_m, wp, gamma, c, omega_radps);
}

double spectral_moment(SpectrumKind kind, double hs_m, double tp_s, double gamma, int n, double lo_radps,
                       double hi_radps) noexcept {
  const double wp = 2.0 * kPi / tp_s;
  const double c = kind == SpectrumKind::kJonswap ? jonswap_normalisation(gamma) : 1.0;
  return simpson([&](double w) { return std::pow(w, n) * density_with(kind, hs_m, wp, gamma, c, w); }, lo_radps,
                 hi_radps, 20000);
}

double spreading_density(double s, double dtheta_rad) noexcept {
  const double d = frames::wrap_pi(dtheta_rad);
  if (std::abs(d) >= kPi / 2.0) return 0.0;
  const double c = std::exp(std::lgamma(s + 1.0) - std::lgamma(s + 0.5)) / std::sqrt(kPi);
  return c * std::pow(std::cos(d), 2.0 * s);
}

bool SeaParams::from_sea_state(int sea_state, SeaParams& out) noexcept {
  const SeaStateRow* r = bales_north_atlantic(sea_state);
  if (r == nullptr) return false;
  out.hs_m = r->hs_mean_m;
  out.tp_s = r->tp_most_probable_s;
  return true;
}

common::Validation SeaParams::validate() const {
  using common::ParamError;
  if (!(hs_m >= 0.0 && hs_m < 30.0)) return ParamError{"hs_m", "must be in [0, 30)"};
  if (!(tp_s > 1.0 && tp_s < 40.0)) return ParamError{"tp_s", "must be in (1, 40)"};
  if (!(gamma >= 1.0 && gamma <= 10.0)) return ParamError{"gamma", "must be in [1, 10]"};
  if (!(spreading_s >= 0.0 && spreading_s <= 100.0)) return ParamError{"spreading_s", "must be in [0, 100]"};
  if (n_frequencies < 1 || n_frequencies > 10000) return ParamError{"n_frequencies", "must be in [1, 10000]"};
  if (n_directions < 1 || n_directions > 1000) return ParamError{"n_directions", "must be in [1, 1000]"};
  if (!(omega_min_over_peak > 0.0 && omega_min_over_peak < omega_max_over_peak))
    return ParamError{"", "frequency band is empty"};
  if (!std::isfinite(toward_deg)) return ParamError{"toward_deg", "must be finite"};
  return {};
}

Sea::Sea(const SeaParams& p) : params_(p) {
  const double wp = 2.0 * kPi / p.tp_s;
  const double c = p.spectrum == SpectrumKind::kJonswap ? jonswap_normalisation(p.gamma) : 1.0;
  const int nf = p.n_frequencies;
  const int nd = p.spreading_s > 0.0 ? p.n_directions : 1;
  const double lo = p.omega_min_over_peak * wp, hi = p.omega_max_over_peak * wp;
  const double dw = (hi - lo) / nf;
  const double theta0 = p.toward_deg * kPi / 180.0;

  const double dth = kPi / nd;
  const std::size_t n = static_cast<std::size_t>(nf) * static_cast<std::size_t>(nd);
  for (auto* v : {&omega_, &k_, &amp_, &eps_, &mu_, &cmu_, &smu_}) v->reserve(n);
  std::vector<double> w(static_cast<std::size_t>(nd)), mu(static_cast<std::size_t>(nd)),
      dw_w(static_cast<std::size_t>(nd)), ph(static_cast<std::size_t>(nd));
  detail::SplitMix64 rng(p.seed);
  for (int i = 0; i < nf; ++i) {
    const double a = lo + dw * i;
    const double e =
        simpson([&](double x) { return density_with(p.spectrum, p.hs_m, wp, p.gamma, c, x); }, a, a + dw, 8);
    // Stratified directions: one random direction inside each direction bin,
    // weighted by the spreading there and normalised per frequency so the
    // row carries exactly the bin's energy. Unlike bin centres this has no
    // direction-discretisation bias in the response statistics.
    double wsum = 0.0;
    for (int j = 0; j < nd; ++j) {
      const auto jj = static_cast<std::size_t>(j);
      dw_w[jj] = a + dw * rng.uniform();
      const double d = nd > 1 ? -kPi / 2.0 + dth * (j + rng.uniform()) : 0.0;
      mu[jj] = theta0 + d;
      w[jj] = nd > 1 ? spreading_density(p.spreading_s, d) : 1.0;
      ph[jj] = 2.0 * kPi * rng.uniform();
      wsum += w[jj];
    }
    for (int j = 0; j < nd; ++j) {
      const auto jj = static_cast<std::size_t>(j);
      omega_.push_back(dw_w[jj]);
      k_.push_back(dw_w[jj] * dw_w[jj] / kGravity_mps2);
      amp_.push_back(std::sqrt(2.0 * e * w[jj] / wsum));
      eps_.push_back(ph[jj]);
      mu_.push_back(mu[jj]);
      cmu_.push_back(std::cos(mu[jj]));
      smu_.push_back(std::sin(mu[jj]));
    }
  }
}

Sea Sea::regular(double amplitude_m, double omega_radps, double toward_deg, double phase_rad) {
  Sea s;
  s.params_.hs_m = 2.0 * std::sqrt(2.0) * amplitude_m;  // Hs = 4 sigma, sigma^2 = a^2/2
  s.params_.tp_s = 2.0 * kPi / omega_radps;
  s.params_.toward_deg = toward_deg;
  s.params_.spreading_s = 0.0;
  s.params_.n_frequencies = 1;
  s.params_.n_directions = 1;
  const double mu = toward_deg * kPi / 180.0;
  s.omega_ = {omega_radps};
  s.k_ = {omega_radps * omega_radps / kGravity_mps2};
  s.amp_ = {amplitude_m};
  s.eps_ = {phase_rad};
  s.mu_ = {mu};
  s.cmu_ = {std::cos(mu)};
  s.smu_ = {std::sin(mu)};
  return s;
}

double Sea::variance_m2() const noexcept {
  double v = 0.0;
  for (double a : amp_) v += 0.5 * a * a;
  return v;
}

double Sea::elevation_m(double x, double y, double t) const noexcept {
  double z = 0.0;
  const std::size_t n = omega_.size();
  for (std::size_t i = 0; i < n; ++i)
    z += amp_[i] * std::cos(omega_[i] * t - k_[i] * (x * cmu_[i] + y * smu_[i]) + eps_[i]);
  return z;
}

Sea::Kinematics Sea::kinematics(const frames::Vec3& p, double t) const noexcept {
  Kinematics out;
  const double depth = p.z() > 0.0 ? p.z() : 0.0;
  double uh_n = 0.0, uh_e = 0.0, wd = 0.0, ah_n = 0.0, ah_e = 0.0, ad = 0.0;
  const std::size_t n = omega_.size();
  for (std::size_t i = 0; i < n; ++i) {
    const double th = omega_[i] * t - k_[i] * (p.x() * cmu_[i] + p.y() * smu_[i]) + eps_[i];
    const double c = std::cos(th), s = std::sin(th);
    const double aw = amp_[i] * omega_[i];
    out.elevation_m += amp_[i] * c;
    out.elevation_rate_mps -= aw * s;
    const double decay = std::exp(-k_[i] * depth);
    const double u = aw * decay * c;  // along mu
    const double du = -aw * omega_[i] * decay * s;
    uh_n += u * cmu_[i];
    uh_e += u * smu_[i];
    ah_n += du * cmu_[i];
    ah_e += du * smu_[i];
    wd += aw * decay * s;  // down = -w_up, w_up = -a w e sin
    ad += aw * omega_[i] * decay * c;
  }
  out.velocity_ned_mps = frames::Vec3(uh_n, uh_e, wd);
  out.acceleration_ned_mps2 = frames::Vec3(ah_n, ah_e, ad);
  return out;
}

FixedPointRecorder::FixedPointRecorder(const Sea& sea, double x, double y, double t0, double dt)
    : sea_(&sea), x_(x), y_(y), t0_(t0), dt_(dt) {
  const std::size_t n = sea.size();
  re_.resize(n);
  im_.resize(n);
  rot_re_.resize(n);
  rot_im_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    rot_re_[i] = std::cos(sea.omega(i) * dt);
    rot_im_[i] = std::sin(sea.omega(i) * dt);
  }
  anchor();
}

void FixedPointRecorder::anchor() noexcept {
  const double t = t0_ + dt_ * static_cast<double>(n_);
  for (std::size_t i = 0; i < re_.size(); ++i) {
    const double th =
        sea_->omega(i) * t - sea_->wavenumber(i) * (x_ * sea_->cos_mu(i) + y_ * sea_->sin_mu(i)) + sea_->phase(i);
    re_[i] = sea_->amplitude(i) * std::cos(th);
    im_[i] = sea_->amplitude(i) * std::sin(th);
  }
}

double FixedPointRecorder::next() noexcept {
  if (n_ != 0 && n_ % 4096 == 0) anchor();
  double z = 0.0;
  const std::size_t n = re_.size();
  for (std::size_t i = 0; i < n; ++i) {
    z += re_[i];
    const double r = re_[i] * rot_re_[i] - im_[i] * rot_im_[i];
    im_[i] = re_[i] * rot_im_[i] + im_[i] * rot_re_[i];
    re_[i] = r;
  }
  ++n_;
  return z;
}

}  // namespace hsim::ship
