#pragma once
// The instructor's command protocol, both ways: a command as the page sends
// it (a JSON object, app/ios/README.md) -> the typed command the dynamics task
// applies (tasks::IosCommand), and a command -> its fields as events.jsonl
// and summary.json (ios.commands) show them. Adding a command is its type
// (flight/commands.hpp), its parser and its row in kParsers and its overload in
// command_fields (which does not compile without it), and its effect in the
// flight step.
#include <string>

#include <nlohmann/json.hpp>

#include "tasks/simulation.hpp"

namespace hsim::app {

inline constexpr double kSeaFadeS = 60.0;  // a sea change's default duration

// The queued form of a request, and, for a reset or a reposition, what to trim.
struct IosRequest {
  tasks::IosCommand command;
  tasks::Simulation::RestartRequest restart;  // cmd::Restart
};

// The request, or the reason it is refused ("" on success): a field
// missing, of the wrong type or outside its range is named with its unit.
std::string parse_ios_command(const nlohmann::json& body, int engine_count, IosRequest& out);

// The command's fields (without seq and kind); `restart`: the placement
// prepared under the command's seq, or null.
nlohmann::json command_fields(const tasks::IosCommand& c, const tasks::Restart* restart);

}  // namespace hsim::app
