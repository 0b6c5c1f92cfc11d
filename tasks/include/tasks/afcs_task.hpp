#pragma once
// The AFCS computer's task: the sensors from the newest state and the stick
// the dynamics step flew (the control selection's output, with the trim
// buttons and the fail-safe while a human flies) through afcs::step;
// publishes the series and parallel-trim actuator commands.
#include <cstdint>

#include "afcs/afcs.hpp"
#include "rt/executive.hpp"
#include "rt/latest.hpp"
#include "tasks/instructor.hpp"
#include "tasks/messages.hpp"

namespace hsim::tasks {

class AfcsTask final : public rt::Task, public Restartable {
 public:
  struct Io {
    const rt::Latest<SimState>& state_sub;
    const rt::Latest<SelectionOut>& selection_sub;
    rt::Latest<AfcsOut>& afcs_pub;
  };
  AfcsTask(const afcs::Params& params, const afcs::ModeRequest& modes, const std::array<double, 4>& trim_stick,
           Io io) noexcept;

  void step(const rt::TickContext& ctx) noexcept override;
  // The IOS's reset or reposition: the AFCS starts again from the new trim.
  void restart(const Restart& r) noexcept override;
  // The IOS's AFCS modes (AfcsBits) as a mode request.
  static afcs::ModeRequest modes_of(std::uint32_t bits) noexcept;

  // The AFCS's sensors in a state.
  static afcs::Sensors sensors(const SimState& s) noexcept;

 private:
  afcs::Params params_;
  afcs::ModeRequest modes_;
  std::array<double, 4> trim_stick_;
  Io io_;
  afcs::State st_;
  std::uint64_t seq_ = 0;
};

}  // namespace hsim::tasks
