if(NOT TARGET hsim_viewer)  # HSIM_BUILD_VIEWER=OFF
  return()
endif()
add_executable(bench_viewer bench_viewer.cpp)
target_link_libraries(bench_viewer PRIVATE hsim_viewer PkgConfig::SDL2 PkgConfig::EPOXY PkgConfig::IMGUI
                      benchmark::benchmark benchmark::benchmark_main)
hsim_defaults(bench_viewer)
