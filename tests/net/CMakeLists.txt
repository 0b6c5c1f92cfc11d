# tests/net/: the network rule of the links (hal/udp_peer_rule.hpp) with real
# sockets across a network namespace the test makes itself. Needs root and
# iproute2; skipped (exit 77) without them.
find_package(Python3 COMPONENTS Interpreter REQUIRED)
add_test(NAME net.strangers_move_nothing
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_strangers.py $<TARGET_FILE:hsim> $<TARGET_FILE:rig-sim>)
set_tests_properties(net.strangers_move_nothing PROPERTIES LABELS integration TIMEOUT 240 RUN_SERIAL TRUE
                     SKIP_RETURN_CODE 77)
