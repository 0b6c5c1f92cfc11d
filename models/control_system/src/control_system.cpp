#include "control_system/control_system.hpp"

#include <string>

namespace hsim::control_system {

common::Validation ControlSystemParams::validate() const {
  if (auto e = swashplate.validate()) return e->within("swashplate");
  for (std::size_t i = 0; i < main_actuators.size(); ++i) {
    if (auto e = main_actuators[i].validate()) return e->within("main_actuator[" + std::to_string(i) + "]");
  }
  if (auto e = tail_actuator.validate()) return e->within("tail_actuator");
  return {};
}

ControlSystem::ControlSystem(const ControlSystemParams& p, double dt_s)
    : p_(p),
      plate_(p.swashplate),
      main_{Actuator(p.main_actuators[0], dt_s), Actuator(p.main_actuators[1], dt_s),
            Actuator(p.main_actuators[2], dt_s)},
      tail_(p.tail_actuator, dt_s),
      inceptor_delay_(p.inceptor_delay_ticks),
      actuator_delay_(p.actuator_delay_ticks) {
  reset(BladePitch{}, Stick{});
}

void ControlSystem::reset(const BladePitch& at, const Stick& stick) noexcept {
  const std::array<double, 3> h = plate_.extensions(at.main);
  for (std::size_t i = 0; i < main_.size(); ++i) main_[i].reset(h[i]);
  tail_.reset(at.tail_rad);
  inceptor_delay_.fill(stick);
  actuator_delay_.fill(at);
  rate_limited_ = at_stop_ = 0;
}

BladePitch ControlSystem::step(const BladePitch& asked) noexcept {
  const BladePitch& cmd = actuator_delay_.step(asked);
  const std::array<double, 3> h = plate_.extensions(cmd.main);
  std::array<double, 3> x{};
  rate_limited_ = at_stop_ = 0;
  for (std::size_t i = 0; i < main_.size(); ++i) {
    x[i] = main_[i].step(h[i]);
    rate_limited_ = static_cast<std::uint8_t>(rate_limited_ | (main_[i].rate_limited() ? 1U << i : 0U));
    at_stop_ = static_cast<std::uint8_t>(at_stop_ | (main_[i].at_stop() ? 1U << i : 0U));
  }
  BladePitch out;
  out.main = plate_.blade_pitch(x);
  out.tail_rad = tail_.step(cmd.tail_rad);
  rate_limited_ = static_cast<std::uint8_t>(rate_limited_ | (tail_.rate_limited() ? 1U << 3 : 0U));
  at_stop_ = static_cast<std::uint8_t>(at_stop_ | (tail_.at_stop() ? 1U << 3 : 0U));
  return out;
}

std::array<std::uint64_t, 4> ControlSystem::rate_limited_steps() const noexcept {
  return {main_[0].rate_limited_steps(), main_[1].rate_limited_steps(), main_[2].rate_limited_steps(),
          tail_.rate_limited_steps()};
}

}  // namespace hsim::control_system
