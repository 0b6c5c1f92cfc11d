# tests/kernel/: the kernel lab. A statically linked test program built from
# the inceptor hal sources runs inside Debian's kernel under qemu (no KVM),
# on a real vcan0 and a real uhid joystick (run-lab.sh). Label: kernel.
if(HSIM_SANITIZE OR HSIM_TSAN)
  return()
endif()
find_library(HSIM_LIBEVDEV_STATIC NAMES libevdev.a)
if(NOT HSIM_LIBEVDEV_STATIC)
  message(STATUS "kernel lab: no static libevdev.a, not built")
  return()
endif()
# Only the inceptor backends (other hal/src files belong to other devices).
file(GLOB _lab_hal CONFIGURE_DEPENDS
  ${CMAKE_SOURCE_DIR}/hal/src/inceptors/inceptor_*.cpp ${CMAKE_SOURCE_DIR}/hal/src/inceptors/can_*.cpp
  ${CMAKE_SOURCE_DIR}/hal/src/inceptors/evdev_*.cpp ${CMAKE_SOURCE_DIR}/hal/src/inceptors/hidraw_*.cpp
  ${CMAKE_SOURCE_DIR}/hal/src/inceptors/udp_inceptor_*.cpp ${CMAKE_SOURCE_DIR}/hal/src/net/udp_peer_rule.cpp)
add_executable(kernel_lab kernel_lab.cpp ${_lab_hal} ${CMAKE_SOURCE_DIR}/rt/src/time.cpp)
target_include_directories(kernel_lab PRIVATE ${CMAKE_SOURCE_DIR}/hal/include ${CMAKE_SOURCE_DIR}/rt/include
                           ${LIBEVDEV_INCLUDE_DIRS})
# fmt header-only: Debian ships no static libfmt.
target_link_libraries(kernel_lab PRIVATE fmt::fmt-header-only ${HSIM_LIBEVDEV_STATIC} GTest::gtest GTest::gtest_main
                      Threads::Threads)
target_link_options(kernel_lab PRIVATE -static)
hsim_defaults(kernel_lab)

set(_lab_cache ${CMAKE_BINARY_DIR}/kernel-cache)
add_test(NAME kernel_can COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run-lab.sh ${_lab_cache} $<TARGET_FILE:kernel_lab>
         --gtest_filter=CanLab.*)
add_test(NAME kernel_hid COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run-lab.sh ${_lab_cache} $<TARGET_FILE:kernel_lab>
         --gtest_filter=HidLab.*)
set_tests_properties(kernel_can kernel_hid PROPERTIES LABELS kernel TIMEOUT 900 RESOURCE_LOCK kernel_cache)
