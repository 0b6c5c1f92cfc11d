#pragma once
// Reader of an aircraft file's [control_system] (keys and units:
// config/aircraft/README.md) into control_system::ControlSystemParams. The delays
// are whole ticks of the executive's step, so the reader works in two
// stages: read_control_system validates everything it can without the step
// (and marks the keys read, so Document::finish accepts them);
// ControlSystemSpec::at_step turns the delays into ticks once the step is
// known, refusing one that is not a whole number of them. Every error is a
// ConfigError "file:line: key: what".
#include <cstdint>
#include <optional>
#include <string>

#include "config/toml_reader.hpp"
#include "control_system/control_system.hpp"
#include "heli/params.hpp"

namespace hsim::config {

struct ControlSystemSpec {
  control_system::ControlSystemParams params;  // the delays' tick counts not yet set
  double inceptor_delay_s = 0.0;
  double actuator_delay_s = 0.0;
  std::string file;
  std::int64_t inceptor_delay_line = 0, actuator_delay_line = 0;
  // The parameters at step dt_s; throws ConfigError when a delay is not a
  // whole number of ticks of dt_s.
  control_system::ControlSystemParams at_step(double dt_s) const;
};

// Empty when the file has no [control_system]: the blades get the rigging's
// angles directly. `rig` is the file's rigging (the actuators' strokes must
// reach every position it asks for).
std::optional<ControlSystemSpec> read_control_system(const Document& doc, const heli::Rigging& rig);

}  // namespace hsim::config
