# The flight step alone (flight/): its stages called by hand, no executive.
hsim_test(test_flight LABEL unit SOURCES test_flight_step.cpp LIBS hsim_flight hsim_config)
