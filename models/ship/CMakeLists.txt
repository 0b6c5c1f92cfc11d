# hsim_models_ship: the sea (spectra, directional spreading, seeded
# realisation, wave kinematics), the ship (low-frequency manoeuvring,
# wave-frequency motion from RAOs, roll oscillator), the flight deck and the
# deck-motion monitor. Pure: Eigen, models/common and models/vecmath only.
file(GLOB _ship_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(hsim_models_ship ${_ship_sources})
target_include_directories(hsim_models_ship PUBLIC include)
target_link_libraries(hsim_models_ship PUBLIC hsim_models_common Eigen3::Eigen PRIVATE hsim_models_vecmath)
hsim_defaults(hsim_models_ship)
