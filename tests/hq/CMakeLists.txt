hsim_test(test_hq LABEL unit SOURCES test_hq.cpp LIBS hsim_models_hq hsim_models_control_system)
find_package(Python3 COMPONENTS Interpreter REQUIRED)
add_test(NAME hq.sweeps_of_the_aw101 COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_hq.py $<TARGET_FILE:hsim>)
set_tests_properties(hq.sweeps_of_the_aw101 PROPERTIES LABELS integration TIMEOUT 900)
