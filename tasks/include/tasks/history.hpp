#pragma once
// The time history: one row of history.csv per `record_every_ticks`
// dynamics steps, pushed by the dynamics task into a ring and written by the
// recorder's thread (tasks/recorder.hpp).
#include <cstdio>

#include "tasks/messages.hpp"
#include "tasks/recorder.hpp"

namespace hsim::tasks {

struct HistoryRow {
  SimState s;
  static const char* csv_header();
  void write_csv(std::FILE* f) const;
};

using HistoryRecorder = Recorder<HistoryRow, 4096>;

}  // namespace hsim::tasks
