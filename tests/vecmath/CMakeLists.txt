hsim_test(test_vecmath LABEL unit
  SOURCES test_vecmath.cpp
  LIBS hsim_models_vecmath)
