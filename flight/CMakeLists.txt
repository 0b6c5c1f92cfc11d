# flight/: one dynamics tick as a pure component (FlightStep, its stages, the
# instructor's commands in force). May include models/ only: no rt/, hal/,
# threads or clocks; included by tasks/ (and its tests).
add_library(hsim_flight src/commands.cpp src/instructed.cpp src/flight_step.cpp)
target_include_directories(hsim_flight PUBLIC include)
target_link_libraries(hsim_flight PUBLIC hsim_models_heli hsim_models_ship hsim_models_airwake hsim_models_contact
  hsim_models_afcs hsim_models_pilot hsim_models_mission hsim_models_control_system)
hsim_defaults(hsim_flight)
# A test build's fault injection (flight::kTestHooks, tasks/test_faults.hpp).
target_compile_definitions(hsim_flight PUBLIC HSIM_TEST_HOOKS=$<BOOL:${HSIM_TEST_HOOKS}>)
