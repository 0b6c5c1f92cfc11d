#pragma once
// The engines and the rotor-speed governor (one component of heli::Model,
// as JSBSim's FGPropulsion is of its executive): N engines, each a
// first-order lag on a torque command limited by the engine's power, and a PI
// governor on rotor speed with anti-windup. Pure: parameters and state in,
// torques and rates out.
#include <array>
#include <cstdint>

#include "heli/params.hpp"

namespace hsim::heli {

struct EngineInput {
  double rotor_speed_radps = 0.0;
  double omega_nominal_radps = 0.0;             // the governor's set point
  double governor_integral_rad = 0.0;           // integral of (Omega_nominal - Omega)
  std::array<double, kMaxEngines> torque_Nm{};  // each engine, referred to the rotor shaft
  std::uint32_t failed = 0;                     // bit i: engine i+1 gives no torque
};

struct EngineOutput {
  double delivered_torque_Nm = 0.0;                    // the engines' sum, on the rotor shaft
  double governor_command_Nm = 0.0;                    // the governor's total demand (before the limits)
  std::array<double, kMaxEngines> torque_rate_Nmps{};  // 0 for the engines the aircraft does not have
  double governor_integral_rate = 0.0;                 // held at 0 while the demand is saturated the same way
};

// The governor's demand is shared by the engines that work, each limited by
// max_power_W / Omega; a failed engine runs down with its time constant.
EngineOutput engines(const Engines& p, const EngineInput& in) noexcept;

}  // namespace hsim::heli
