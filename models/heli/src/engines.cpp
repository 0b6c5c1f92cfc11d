#include "heli/engines.hpp"

#include <algorithm>

namespace hsim::heli {

EngineOutput engines(const Engines& en, const EngineInput& in) noexcept {
  const double big_omega = in.rotor_speed_radps;
  EngineOutput t;
  const double omega_err = in.omega_nominal_radps - big_omega;
  t.governor_command_Nm = en.governor_kp_Nmsprad * omega_err + en.governor_ki_Nmprad * in.governor_integral_rad;
  const double q_max_each = en.max_power_W / std::max(big_omega, 0.1 * in.omega_nominal_radps);
  int working = en.count;
  for (int k = 0; k < en.count; ++k) {
    if (((in.failed >> k) & 1U) != 0) --working;
  }
  const double q_cmd_each = working > 0 ? std::clamp(t.governor_command_Nm / working, 0.0, q_max_each) : 0.0;
  for (int k = 0; k < kMaxEngines; ++k) {
    const auto u = static_cast<std::size_t>(k);
    if (k < en.count) {
      const double target = ((in.failed >> k) & 1U) != 0 ? 0.0 : q_cmd_each;
      t.torque_rate_Nmps[u] = (target - in.torque_Nm[u]) / en.time_constant_s;
      t.delivered_torque_Nm += in.torque_Nm[u];
    } else {
      t.torque_rate_Nmps[u] = 0.0;
    }
  }
  // Integrator anti-windup: hold while the command is saturated the same way
  // (and while no engine works).
  const bool sat_hi = (working == 0 || t.governor_command_Nm / working >= q_max_each) && omega_err > 0;
  const bool sat_lo = t.governor_command_Nm <= 0.0 && omega_err < 0;
  t.governor_integral_rate = (sat_hi || sat_lo) ? 0.0 : omega_err;
  return t;
}

}  // namespace hsim::heli
