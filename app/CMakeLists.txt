# app/: the `hsim` command, the composition root. May include everything.
# Every cmd_*.cpp is one subcommand (it registers itself).
file(GLOB _cmd_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/campaign/*.cpp)
add_executable(hsim ${_cmd_sources})
target_include_directories(hsim PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hsim PRIVATE hsim_tasks hsim_hal hsim_config hsim_rt CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json)
foreach(_m IN ITEMS heli ship contact afcs pilot motion loading)
  if(TARGET hsim_models_${_m})
    target_link_libraries(hsim PRIVATE hsim_models_${_m})
  endif()
endforeach()
hsim_defaults(hsim)
