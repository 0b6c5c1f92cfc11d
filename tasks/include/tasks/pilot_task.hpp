#pragma once
// The automatic pilot's task: the newest state, seen relative to the ship's
// mean deck, through pilot::step; publishes its stick and mission phase.
// With the automatic pilot off it publishes the trim stick (hands off).
#include <cstdint>

#include "pilot/pilot.hpp"
#include "rt/executive.hpp"
#include "rt/latest.hpp"
#include "tasks/instructor.hpp"
#include "tasks/messages.hpp"

namespace hsim::tasks {

class PilotTask final : public rt::Task, public Restartable {
 public:
  struct Io {
    const rt::Latest<SimState>& state_sub;
    rt::Latest<PilotOut>& pilot_pub;
  };
  PilotTask(const pilot::Params& params, const pilot::Trim& trim, bool flies, Io io) noexcept
      : params_(params), trim_(trim), flies_(flies), io_(io) {}

  // Flies when the scenario says so, or once the IOS engaged it
  // (SimState::autopilot_engaged); otherwise hands off at the trim.
  void step(const rt::TickContext& ctx) noexcept override;
  // The IOS's reset or reposition: the pilot starts again from the new trim.
  void restart(const Restart& r) noexcept override {
    trim_ = r.trim;
    st_ = pilot::State{};
  }

  // What the automatic pilot perceives of a state (its guidance frame).
  static pilot::Situation situation(const SimState& s) noexcept;

 private:
  pilot::Params params_;
  pilot::Trim trim_;
  bool flies_;
  Io io_;
  pilot::State st_;
  std::uint64_t seq_ = 0;
};

}  // namespace hsim::tasks
