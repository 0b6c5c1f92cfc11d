if(NOT TARGET hsim_viewer)  # HSIM_BUILD_VIEWER=OFF
  return()
endif()
# The viewer (viewer/README.md): its core without a window (unit), and
# what it draws, read back from an offscreen framebuffer under Xvfb with
# Mesa's llvmpipe (integration; the binary runs inside xvfb-run).
hsim_test(test_viewer_core LABEL unit
  SOURCES test_viewer_core.cpp
  LIBS hsim_viewer_core)
add_executable(test_viewer_render test_viewer_render.cpp)
target_link_libraries(test_viewer_render PRIVATE hsim_viewer PkgConfig::SDL2 PkgConfig::EPOXY PkgConfig::IMGUI ${CMAKE_DL_LIBS}
                      GTest::gtest GTest::gtest_main)
hsim_defaults(test_viewer_render)
find_program(HSIM_XVFB_RUN xvfb-run)
if(HSIM_XVFB_RUN)
  add_test(NAME viewer.draws_under_xvfb
           COMMAND ${HSIM_XVFB_RUN} -a -n 90 -s "-screen 0 1280x1024x24" $<TARGET_FILE:test_viewer_render>)
  # Under the sanitizers: Mesa's llvmpipe keeps its JIT and driver state to the process's end,
  # which LeakSanitizer reports as leaks in libLLVM and libgallium, not in hsim: leaks are not
  # checked here (the viewer's own code is, in test_viewer_core and the fuzzer).
  set_tests_properties(viewer.draws_under_xvfb PROPERTIES LABELS integration TIMEOUT 300
                       ENVIRONMENT "LIBGL_ALWAYS_SOFTWARE=1;ASAN_OPTIONS=detect_leaks=0")
else()
  message(STATUS "tests/viewer: no xvfb-run, the drawing tests are not registered")
endif()
# hsim view as started by a pilot: the waiting banner, a real run's stream
# replayed for 30 s of simulated time with bad datagrams mixed in, LINK LOST
# (check_view.py; its long variant: check_view.py HSIM 600).
find_package(Python3 COMPONENTS Interpreter REQUIRED)
if(HSIM_XVFB_RUN)
  add_test(NAME viewer.view_waits_replays_and_loses_the_link
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_view.py $<TARGET_FILE:hsim>
                   $<IF:$<BOOL:${HSIM_SANITIZE}>,10,30>)  # the sanitized tree: the same path, 10 s of it
  set_tests_properties(viewer.view_waits_replays_and_loses_the_link PROPERTIES LABELS integration TIMEOUT 600
                       ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
endif()
# The OpenXR path through Debian's real loader against a test runtime (Debian 12 has none).
add_library(hsim_xr_test_runtime SHARED xr_test_runtime.cpp)
target_link_libraries(hsim_xr_test_runtime PRIVATE PkgConfig::EPOXY PkgConfig::OPENXR PkgConfig::STB PkgConfig::X11)
hsim_defaults(hsim_xr_test_runtime)
file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/xr_test_runtime.json
     CONTENT "{\"file_format_version\": \"1.0.0\", \"runtime\": {\"name\": \"hsim test runtime\", \"library_path\": \"$<TARGET_FILE:hsim_xr_test_runtime>\"}}\n")
if(HSIM_XVFB_RUN)
  add_test(NAME viewer.xr_stereo_through_the_openxr_loader
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_view_xr.py $<TARGET_FILE:hsim>
                   ${CMAKE_CURRENT_BINARY_DIR}/xr_test_runtime.json)
  set_tests_properties(viewer.xr_stereo_through_the_openxr_loader PROPERTIES LABELS integration TIMEOUT 300
                       ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
endif()
