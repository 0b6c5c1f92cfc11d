hsim_test(test_heli LABEL unit
  SOURCES test_components.cpp test_isa_airfoil.cpp test_aircraft_config.cpp test_tail_wake.cpp test_blade_dynamics.cpp test_hover.cpp test_robustness.cpp test_failures.cpp test_air_field.cpp
  LIBS hsim_models_heli hsim_config hsim_alloc_counter)
hsim_test(test_heli_trim LABEL integration
  SOURCES test_trim.cpp
  LIBS hsim_models_heli hsim_config)
