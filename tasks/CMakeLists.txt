# tasks/: the periodic tasks that wire models and hal to the executive.
# May include flight/, rt/, hal/, models/ and config/; included only by app/.
file(GLOB _task_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(hsim_tasks ${_task_sources})
target_include_directories(hsim_tasks PUBLIC include)
target_link_libraries(hsim_tasks PUBLIC hsim_flight hsim_rt hsim_hal hsim_config hsim_models_heli hsim_models_ship hsim_models_airwake
  hsim_models_contact hsim_models_afcs hsim_models_pilot hsim_models_mission hsim_models_control_system fmt::fmt)
hsim_defaults(hsim_tasks)
target_compile_definitions(hsim_tasks PUBLIC HSIM_TEST_HOOKS=$<BOOL:${HSIM_TEST_HOOKS}>)
