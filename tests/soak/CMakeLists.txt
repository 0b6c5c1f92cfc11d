# The soak's short version (tools/soak/README.md): 180 s of real time with cyclictest beside it,
# every fault of a cycle injected once, then the SIGKILL run; the soak's own checks decide.
# Not under the sanitizers (their slowdown is not what a soak measures); needs the test build's
# fault injection (HSIM_TEST_HOOKS).
if(NOT HSIM_SANITIZE AND NOT HSIM_TSAN AND HSIM_TEST_HOOKS)
  find_package(Python3 COMPONENTS Interpreter REQUIRED)
  add_test(NAME soak.short_with_faults
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/tools/soak/soak --duration-s 180 --kill-run-s 20
            --hsim $<TARGET_FILE:hsim> --rig-sim $<TARGET_FILE:rig-sim>
            --out ${CMAKE_CURRENT_BINARY_DIR}/soak-180s --check)
  set_tests_properties(soak.short_with_faults PROPERTIES LABELS integration TIMEOUT 900 RUN_SERIAL TRUE)
endif()
