# hsim_models_mission: what a deck-landing mission decides each step, as pure
# components: who flies (control selection and the takeover), where the
# aircraft is relative to the ship, and how the mission ended (the judge).
# Pure: Eigen, models/common and the models it judges (heli, contact, ship, pilot).
add_library(hsim_models_mission src/control_selection.cpp src/ship_relative.cpp src/judge.cpp)
target_include_directories(hsim_models_mission PUBLIC include)
target_link_libraries(hsim_models_mission PUBLIC hsim_models_common hsim_models_heli hsim_models_contact
  hsim_models_ship hsim_models_pilot)
hsim_defaults(hsim_models_mission)
