#pragma once
// Everything of the rotor system that heli::Model integrates, besides the
// fuselage: the blades, the main rotor's inflow and speed, the tail rotor's
// inflow, the engines and the governor.
#include <array>
#include <type_traits>

#include "heli/params.hpp"

namespace hsim::heli {

struct RotorState {
  std::array<double, kMaxBlades> flap_rad{};  // beta, up positive
  std::array<double, kMaxBlades> flap_rate_radps{};
  std::array<double, kMaxBlades> lag_rad{};  // zeta, positive lagging (against rotation)
  std::array<double, kMaxBlades> lag_rate_radps{};
  std::array<double, 3> inflow{};                      // Pitt-Peters lambda0, lambda_s, lambda_c (hub axes, / Omega R)
  double azimuth_rad = 0.0;                            // blade 0, from the tail in the direction of rotation, wrapped
  double speed_radps = 0.0;                            // Omega
  double tail_inflow = 0.0;                            // tail-rotor induced inflow nu (/ Omega_tr R_tr), lagged
  std::array<double, kMaxEngines> engine_torque_Nm{};  // each engine, referred to the rotor shaft
  double governor_integral_rad = 0.0;                  // integral of (Omega_nominal - Omega)
};
static_assert(std::is_trivially_copyable_v<RotorState>);

}  // namespace hsim::heli
