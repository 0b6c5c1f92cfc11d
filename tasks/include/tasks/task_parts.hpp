#pragma once
// What the schedule's rows make their tasks from (tasks/schedule.hpp, the
// `make` column): the simulation's setup, its models, the start, the channels
// and the instructor's link. Simulation fills it once, off the periodic path.
#include "flight/flight_step.hpp"
#include "hal/visual/visual_scene.hpp"
#include "heli/model.hpp"
#include "pilot/pilot.hpp"
#include "tasks/data_path.hpp"
#include "tasks/history.hpp"
#include "tasks/instructor.hpp"
#include "tasks/sim_setup.hpp"

namespace hsim::tasks {

struct TaskParts {
  const SimSetup& setup;
  flight::FlightModels models;
  const heli::State& start;  // the trimmed start, placed relative to the ship
  const pilot::Trim& trim;
  DataPath& data;
  InstructorLink& instructor;
  HistoryRecorder& recorder;
  hal::VisualScene& scene;  // what the visual task describes to a viewer (its make fills it)
};

}  // namespace hsim::tasks
