#pragma once
// The scene the viewer's tests draw and compute with: the AW101-class
// aircraft and FREMM-class frigate of config/ (their files' figures), a sea
// of 20 x 5 components (all drawn) or calm.
#include "hal/visual/visual_scene.hpp"

namespace hsim::test {

inline hal::VisualScene aw101_scene(bool calm = false) {
  hal::VisualScene s;
  s.run_id = 7;
  hal::set_scene_name(s.scenario, "test");
  s.sea = calm ? hal::VisualSceneSea{}
               : hal::VisualSceneSea{hal::SceneSpectrum::kJonswap, 20, 5, 42, 3.25, 9.7, 3.3, 210.0, 1.0, 0.5, 5.0};
  s.ship = {135.0, 19.7, 5.0, {-55.0, 0.0, -6.0}, -12.0, 10.0, 8.5};
  s.heli.rotor_clockwise = true;
  s.heli.blade_count = 5;
  s.heli.tail_blade_count = 4;
  s.heli.rotor_radius_m = 9.295;
  s.heli.hub_body_m = {0.15, 0.0, -2.60};
  s.heli.tail_rotor_radius_m = 2.005;
  s.heli.tail_hub_body_m = {-11.30, 0.0, -1.80};
  s.heli.pilot_eye_body_m = {5.87, 0.65, -0.60};
  s.heli.nose_gear_body_m = {5.57, 0.0, 1.90};
  s.heli.main_gear_body_m = {-1.40, 2.25, 1.90};
  s.heli.rotor_omega_nominal_radps = 21.98;
  s.max_torque_fraction = 1.0;
  s.dynamics_dt_s = 0.0026;
  return s;
}

}  // namespace hsim::test
