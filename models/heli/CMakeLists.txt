# hsim_models_heli: the blade-resolved helicopter flight model and its trim.
# Pure: Eigen, models/common, models/atmosphere and models/vecmath only.
add_library(hsim_models_heli src/airfoil.cpp src/params.cpp src/main_rotor.cpp src/tail_rotor.cpp src/airframe.cpp
  src/engines.cpp src/model.cpp src/trim.cpp src/manoeuvre.cpp)
target_include_directories(hsim_models_heli PUBLIC include)
target_link_libraries(hsim_models_heli PUBLIC hsim_models_common hsim_models_atmosphere PRIVATE hsim_models_vecmath)
hsim_defaults(hsim_models_heli)
