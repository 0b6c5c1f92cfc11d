# models/loading: force-feel model of the control-loading system (per axis:
# gradient, breakout, friction, damping, soft stops, detents, trim). Pure.
add_library(hsim_models_loading src/force_feel.cpp)
target_include_directories(hsim_models_loading PUBLIC include)
hsim_defaults(hsim_models_loading)
target_link_libraries(hsim_models_loading PUBLIC hsim_models_common)
