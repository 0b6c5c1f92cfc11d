#pragma once
// The ADS-33E-PRF small-amplitude attitude metrics from an attitude
// frequency response (attitude per unit control), as the standard defines
// them (ADS-33E-PRF, US Army AMCOM, 2000, sections 3.3.2.1 and 3.4.1.1):
//
//   omega_180     the frequency at which the phase falls through -180 deg
//                 (the first such fall above the phase's highest point: at
//                 the lowest frequencies a hovering helicopter's attitude
//                 response can sit near -180 deg, from its slow modes,
//                 before it rises and falls through it for good);
//   phase bandwidth   where the phase is -135 deg (45 deg phase margin);
//   gain bandwidth    where the gain is 6 dB above the gain at omega_180;
//   bandwidth     rate-response types: the lesser of the two; attitude-
//                 command types: the phase bandwidth (or the gain one if
//                 it is lower: the response is then gain-margin limited);
//   phase delay   tau_p = -(phase(2 omega_180) + 180 deg) / (57.3 * 2 omega_180).
//
// Each figure is NaN when the response does not reach it within the
// estimated range (say, the phase never reaches -180 deg below 20 rad/s).
#include "hq/frequency_response.hpp"

namespace hsim::hq {

struct AttitudeMetrics {
  double w180_radps = 0.0;
  double bandwidth_phase_radps = 0.0;
  double bandwidth_gain_radps = 0.0;
  double bandwidth_radps = 0.0;
  double phase_delay_s = 0.0;
  // The same from the slope of a least-squares line through the phase
  // between omega_180 and 2 omega_180 (tau_p = -slope / (2 * 57.3)): equal
  // to the two-point figure where the phase is linear there, and the one
  // to use where a rotor mode bends it (the two points then see the bend).
  double phase_delay_fit_s = 0.0;
  double phase_fit_r2 = 0.0;       // how straight the phase is there (1: a line)
  double coherence_at_w180 = 0.0;  // the estimate's coherence where it matters
  double coherence_at_bandwidth = 0.0;
};

// `attitude_command`: the response type (ACAH) - the bandwidth is then the
// phase bandwidth unless the gain bandwidth is lower.
AttitudeMetrics attitude_metrics(const FrequencyResponse& r, bool attitude_command = false);

// hdot / delta = K e^(-tau s) / (T s + 1), fitted to the frequency response
// up to w_max weighted by coherence, as a relative error: tau (0 to 0.5 s,
// by 2 ms) and T (0.2 to 40 s, 1 % apart) by a grid, K by least squares at
// each. The heave response's equivalent time constant and delay.
struct FirstOrderFit {
  double gain = 0.0, time_constant_s = 0.0, delay_s = 0.0;
  double rms_relative_error = 0.0;  // of the fit, over the points used
};
FirstOrderFit fit_first_order_delay(const FrequencyResponse& r, double w_max_radps);

// The frequency where `v` (sampled on r.w_radps) first crosses `level`
// above `from_radps`, going from above to below (or below to above when
// `rising`), linear in log w; NaN if it does not.
double crossing(const FrequencyResponse& r, const std::vector<double>& v, double level, bool rising = false,
                double from_radps = 0.0);

}  // namespace hsim::hq
