#include "hal/inceptors/inceptor_calibration.hpp"

#include <algorithm>
#include <cmath>

namespace hsim::hal {

double Calibration::apply(double raw) const noexcept {
  double x = 0.0;
  if (centred) {
    if (raw >= centre) {
      x = max > centre ? (raw - centre) / (max - centre) : 0.0;
    } else {
      x = centre > min ? (raw - centre) / (centre - min) : 0.0;
    }
    x = std::clamp(x, -1.0, 1.0);
    if (deadband > 0.0) {
      const double m = std::fabs(x);
      x = m <= deadband ? 0.0 : std::copysign((m - deadband) / (1.0 - deadband), x);
    }
    if (curve > 0.0) x = (1.0 - curve) * x + curve * x * x * x;
    if (invert) x = -x;
    return std::clamp(x, -1.0, 1.0);
  }
  x = max > min ? (raw - min) / (max - min) : 0.0;
  x = std::clamp(x, 0.0, 1.0);
  if (curve > 0.0) x = (1.0 - curve) * x + curve * x * x * x;
  if (invert) x = 1.0 - x;
  return std::clamp(x, 0.0, 1.0);
}

std::string Calibration::check() const {
  if (!std::isfinite(min) || !std::isfinite(centre) || !std::isfinite(max)) return "min, centre and max must be finite";
  if (centred && !(min < centre && centre < max)) return "min < centre < max is required";
  if (!centred && !(min < max)) return "min < max is required";
  if (!(deadband >= 0.0 && deadband <= 0.5)) return "deadband must be in [0, 0.5]";
  if (!(curve >= 0.0 && curve <= 1.0)) return "curve must be in [0, 1]";
  return {};
}

void Calibration::take_device_range(double lo, double hi) noexcept {
  min = lo;
  max = hi;
  centre = 0.5 * (lo + hi);
}

}  // namespace hsim::hal
