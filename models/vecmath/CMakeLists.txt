# hsim_models_vecmath: short-array atan2 and sincos through SLEEF's
# deterministic vector functions, the widest kernels the CPU supports chosen
# at load time. Pure: SLEEF only.
add_library(hsim_models_vecmath src/vecmath.cpp src/sse2.cpp src/avx.cpp src/avx512.cpp)
target_include_directories(hsim_models_vecmath PUBLIC include)
target_link_libraries(hsim_models_vecmath PRIVATE PkgConfig::SLEEF)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64|amd64")
  # Only these two files; they hold nothing but the calls into SLEEF.
  set_source_files_properties(src/avx.cpp PROPERTIES COMPILE_OPTIONS -mavx)
  set_source_files_properties(src/avx512.cpp PROPERTIES COMPILE_OPTIONS -mavx512f)
endif()
hsim_defaults(hsim_models_vecmath)
