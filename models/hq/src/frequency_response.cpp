#include "hq/frequency_response.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <numbers>

namespace hsim::hq {
namespace {

using cd = std::complex<double>;
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

struct Spectra {
  double gxx = 0.0, gyy = 0.0;
  cd gxy{0.0, 0.0};
};

// The Hann window of `n` samples.
std::vector<double> hann(std::size_t n) {
  std::vector<double> h(n);
  for (std::size_t i = 0; i < n; ++i) {
    h[i] = 0.5 * (1.0 - std::cos(2.0 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(n - 1)));
  }
  return h;
}

// The Welch averages at w of segments as long as the window `h`.
Spectra welch(std::span<const double> x, std::span<const double> y, double dt, double w, const std::vector<double>& h,
              double overlap) {
  Spectra s;
  const std::size_t n = h.size();
  const std::size_t hop =
      std::max<std::size_t>(1, static_cast<std::size_t>(std::llround(static_cast<double>(n) * (1.0 - overlap))));
  // The rotation per sample.
  const cd step = std::polar(1.0, -w * dt);
  for (std::size_t start = 0; start + n <= x.size(); start += hop) {
    double mx = 0.0, my = 0.0;
    for (std::size_t i = 0; i < n; ++i) mx += x[start + i], my += y[start + i];
    mx /= static_cast<double>(n);
    my /= static_cast<double>(n);
    cd X{0.0, 0.0}, Y{0.0, 0.0}, e{1.0, 0.0};
    for (std::size_t i = 0; i < n; ++i) {
      X += h[i] * (x[start + i] - mx) * e;
      Y += h[i] * (y[start + i] - my) * e;
      e *= step;
      if ((i & 255U) == 255U) e /= std::abs(e);  // keep the rotation on the unit circle
    }
    s.gxx += std::norm(X);
    s.gyy += std::norm(Y);
    s.gxy += std::conj(X) * Y;
  }
  return s;
}

double interp(const std::vector<double>& w, const std::vector<double>& v, double at) {
  if (w.empty() || !(at >= w.front() && at <= w.back())) return kNan;
  const auto it = std::lower_bound(w.begin(), w.end(), at);
  const std::size_t j = static_cast<std::size_t>(it - w.begin());
  if (j == 0) return v.front();
  const double a = std::log(w[j - 1]), b = std::log(w[j]);
  const double f = b > a ? (std::log(at) - a) / (b - a) : 0.0;
  return v[j - 1] + f * (v[j] - v[j - 1]);
}

}  // namespace

double FrequencyResponse::gain_db_at(double w) const noexcept { return interp(w_radps, gain_db, w); }
double FrequencyResponse::phase_deg_at(double w) const noexcept { return interp(w_radps, phase_deg, w); }
double FrequencyResponse::coherence_at(double w) const noexcept { return interp(w_radps, coherence, w); }

FrequencyResponse estimate_frequency_response(std::span<const double> x, std::span<const double> y, double dt,
                                              const FrfOptions& o) {
  FrequencyResponse r;
  const std::size_t len = std::min(x.size(), y.size());
  x = x.first(len);
  y = y.first(len);
  const double record_s = static_cast<double>(len) * dt;
  // Each window that fits the record, built once.
  std::vector<std::vector<double>> windows;
  for (double win : o.windows_s) {
    windows.push_back(win <= record_s ? hann(static_cast<std::size_t>(win / dt)) : std::vector<double>{});
  }
  double previous = kNan;
  for (std::size_t k = 0; k < o.points; ++k) {
    const double f = o.points > 1 ? static_cast<double>(k) / static_cast<double>(o.points - 1) : 0.0;
    const double w = o.w_min_radps * std::pow(o.w_max_radps / o.w_min_radps, f);
    double best_coh = -1.0, best_win = kNan;
    cd best_h{kNan, kNan};
    for (std::size_t j = 0; j < o.windows_s.size(); ++j) {
      const double win = o.windows_s[j];
      if (windows[j].empty() || w * win < 2.0 * std::numbers::pi * o.min_cycles) continue;
      const Spectra s = welch(x, y, dt, w, windows[j], o.overlap);
      if (!(s.gxx > 0.0) || !(s.gyy > 0.0)) continue;
      const double coh = std::norm(s.gxy) / (s.gxx * s.gyy);
      if (coh > best_coh) {
        best_coh = coh;
        best_win = win;
        best_h = s.gxy / s.gxx;
      }
    }
    if (best_coh < 0.0) continue;  // no window holds enough periods of this frequency
    double ph = std::arg(best_h) * 180.0 / std::numbers::pi;
    if (std::isnan(previous)) {
      while (ph > 90.0) ph -= 360.0;
      while (ph <= -270.0) ph += 360.0;
    } else {
      while (ph - previous > 180.0) ph -= 360.0;
      while (ph - previous < -180.0) ph += 360.0;
    }
    previous = ph;
    r.w_radps.push_back(w);
    r.gain_db.push_back(20.0 * std::log10(std::abs(best_h)));
    r.phase_deg.push_back(ph);
    r.coherence.push_back(std::clamp(best_coh, 0.0, 1.0));
    r.window_s.push_back(best_win);
  }
  return r;
}

}  // namespace hsim::hq
