# config/: TOML data files (aircraft/, ship/, scenarios/, rig/, executive.toml)
# and the validating readers that turn them into the models' const parameter
# structs. May include models/ and rt/ headers; nothing includes config/
# except tasks/ and app/. Every src/*.cpp is part of the library; a reader
# links the model library whose parameters it fills (see below).
file(GLOB _config_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(hsim_config ${_config_sources})
target_include_directories(hsim_config PUBLIC include)
target_link_libraries(hsim_config PUBLIC PkgConfig::TOMLPP fmt::fmt hsim_rt hsim_models_common)
foreach(_m IN ITEMS heli ship airwake contact afcs pilot motion loading control_system)
  if(TARGET hsim_models_${_m})
    target_link_libraries(hsim_config PUBLIC hsim_models_${_m})
  endif()
endforeach()
# The rig reader (rig_config.cpp) fills hal's device structs.
target_link_libraries(hsim_config PUBLIC hsim_hal)
target_compile_definitions(hsim_config PUBLIC HSIM_CONFIG_DIR="${CMAKE_SOURCE_DIR}/config")
hsim_defaults(hsim_config)
