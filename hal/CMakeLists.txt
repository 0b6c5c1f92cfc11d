# hal/: inceptors and I/O devices (evdev, hidraw, SocketCAN, UDP, replay,
# scripted, visual links), one subfolder per device family (inceptors, visual,
# motion, loading, net). May include rt/ only. Linux specifics stay here.
# Every src/<family>/*.cpp is part of the library.
file(GLOB _hal_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*/*.cpp)
if(_hal_sources)
  add_library(hsim_hal ${_hal_sources})
  target_include_directories(hsim_hal PUBLIC include)
  target_link_libraries(hsim_hal PUBLIC hsim_rt PkgConfig::LIBEVDEV)
  hsim_defaults(hsim_hal)
else()
  add_library(hsim_hal INTERFACE)
  target_include_directories(hsim_hal INTERFACE include)
  target_link_libraries(hsim_hal INTERFACE hsim_rt)
endif()
