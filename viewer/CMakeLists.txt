# viewer/: `hsim view`, the pilot's display (README.md here). May include
# hal/ (the datagrams), rt/ (clock, histograms) and models/ship (the sea, so
# the waves drawn are the ship's own). Two libraries: the core (datagrams,
# views, sea, meshes, cockpit figures: no window, tested directly) and the
# window (SDL2, OpenGL 3.3 through libepoxy, Dear ImGui, OpenXR).
pkg_check_modules(SDL2 REQUIRED IMPORTED_TARGET GLOBAL sdl2)
pkg_check_modules(EPOXY REQUIRED IMPORTED_TARGET GLOBAL epoxy)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET GLOBAL imgui)
pkg_check_modules(OPENXR REQUIRED IMPORTED_TARGET GLOBAL openxr)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET GLOBAL stb)
pkg_check_modules(X11 REQUIRED IMPORTED_TARGET GLOBAL x11)  # the OpenXR session's GLX binding

add_library(hsim_viewer_core src/link.cpp src/view.cpp src/sea_surface.cpp src/meshes.cpp src/flight_data.cpp)
target_include_directories(hsim_viewer_core PUBLIC include)
target_link_libraries(hsim_viewer_core PUBLIC hsim_hal hsim_rt hsim_models_ship Eigen3::Eigen PRIVATE fmt::fmt)
hsim_defaults(hsim_viewer_core)

add_library(hsim_viewer src/renderer.cpp src/overlay.cpp src/app.cpp src/xr.cpp)
target_link_libraries(hsim_viewer PUBLIC hsim_viewer_core
                      PRIVATE PkgConfig::SDL2 PkgConfig::EPOXY PkgConfig::IMGUI PkgConfig::OPENXR PkgConfig::STB PkgConfig::X11
                              fmt::fmt nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS})
hsim_defaults(hsim_viewer)
