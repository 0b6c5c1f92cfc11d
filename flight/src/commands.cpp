#include "flight/commands.hpp"

namespace hsim::flight {

const char* to_string(IosCommandKind k) noexcept {
  switch (k) {
    case IosCommandKind::kFreeze: return "freeze";
    case IosCommandKind::kRun: return "run";
    case IosCommandKind::kWind: return "wind";
    case IosCommandKind::kRestart: return "restart";
    case IosCommandKind::kShip: return "ship";
    case IosCommandKind::kAutopilot: return "autopilot";
    case IosCommandKind::kAfcs: return "afcs";
    case IosCommandKind::kFailure: return "failure";
    case IosCommandKind::kSea: return "sea";
  }
  return "?";
}

const char* to_string(Failure f) noexcept {
  switch (f) {
    case Failure::kEngine: return "engine";
    case Failure::kAllEngines: return "all_engines";
    case Failure::kSas: return "sas";
    case Failure::kTailRotorDrive: return "tail_rotor_drive";
    case Failure::kInceptor: return "inceptor";
    case Failure::kCount: break;
  }
  return "?";
}

}  // namespace hsim::flight
