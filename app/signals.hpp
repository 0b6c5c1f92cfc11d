#pragma once
// Ctrl-C (SIGINT) and SIGTERM end a run cleanly: the handler only asks the
// executive to stop; the run then writes its report as usual.
#include "rt/executive.hpp"

namespace hsim::app {

class StopOnSignal {
 public:
  explicit StopOnSignal(rt::Executive& ex);
  ~StopOnSignal();
  StopOnSignal(const StopOnSignal&) = delete;
  StopOnSignal& operator=(const StopOnSignal&) = delete;
  static bool interrupted() noexcept;
  static int signal_number() noexcept;  // the signal that ended the run (SIGINT, SIGTERM), 0 = none
};

}  // namespace hsim::app
