hsim_test(test_mission LABEL unit SOURCES test_control_selection.cpp test_ship_relative.cpp test_judge.cpp
  LIBS hsim_models_mission)
