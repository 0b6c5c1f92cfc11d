#include "control_system/delay.hpp"

#include <cmath>
#include <cstdio>

namespace hsim::control_system {

bool delay_ticks(double delay_s, double dt_s, std::size_t& ticks, std::string& why) {
  char buf[200];
  if (!(delay_s >= 0.0 && delay_s <= 10.0)) {
    std::snprintf(buf, sizeof buf, "%g s must be in [0, 10] s", delay_s);
    why = buf;
    return false;
  }
  const double n = delay_s / dt_s;
  const double whole = std::round(n);
  if (std::abs(n - whole) > 1e-6) {
    std::snprintf(buf, sizeof buf, "%g s is not a whole number of ticks of %g ms (%.4f ticks; %g or %g s would be)",
                  delay_s, dt_s * 1e3, n, std::floor(n) * dt_s, std::ceil(n) * dt_s);
    why = buf;
    return false;
  }
  ticks = static_cast<std::size_t>(whole);
  return true;
}

}  // namespace hsim::control_system
