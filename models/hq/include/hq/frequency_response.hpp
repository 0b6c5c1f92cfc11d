#pragma once
// A frequency response from time histories, not from a model chosen first:
// the spectral estimate H = G_xy / G_xx with its coherence
// gamma^2 = |G_xy|^2 / (G_xx G_yy), averaged over overlapping Hann-windowed
// segments (Welch), for several window lengths at once and, at each
// frequency, the window that gives the highest coherence (the composite
// window of CIFER practice: long windows for the low frequencies, short
// ones, with more averages, for the high). The spectra are evaluated at
// log-spaced frequencies directly (a DFT at each frequency), not on an FFT's
// linear grid: the handling-qualities metrics want 0.1 to 20 rad/s evenly
// on a log scale.
#include <cstddef>
#include <span>
#include <vector>

namespace hsim::hq {

struct FrfOptions {
  double w_min_radps = 0.1;
  double w_max_radps = 20.0;
  std::size_t points = 120;                                    // log-spaced
  std::vector<double> windows_s{60.0, 40.0, 20.0, 10.0, 5.0};  // only those that fit the record
  double overlap = 0.75;                                       // of a window
  // A Hann window is used at w only if it holds this many periods (fewer,
  // and its main lobe, 4 pi / T wide, leaks the neighbouring and the
  // negative frequencies into the estimate: 2 periods gave 1.5 dB and 10 deg
  // of bias on a first-order lag at 0.2 rad/s). No estimate is given below
  // the lowest such frequency (0.63 rad/s for a 60 s window): a 90 s sweep
  // cannot say more there.
  double min_cycles = 6.0;
};

struct FrequencyResponse {
  std::vector<double> w_radps;
  std::vector<double> gain_db;    // 20 log10 |H|
  std::vector<double> phase_deg;  // unwrapped from the lowest frequency, starting within (-270, 90]
  std::vector<double> coherence;  // gamma^2 in [0, 1]
  std::vector<double> window_s;   // the window each point came from
  // Linear interpolation in log w; NaN outside the range.
  double gain_db_at(double w) const noexcept;
  double phase_deg_at(double w) const noexcept;
  double coherence_at(double w) const noexcept;
};

// x: the input (the control), y: the output, both sampled at dt_s, same
// length. Means are removed per segment.
FrequencyResponse estimate_frequency_response(std::span<const double> x, std::span<const double> y, double dt_s,
                                              const FrfOptions& o = {});

}  // namespace hsim::hq
