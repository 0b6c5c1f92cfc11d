#pragma once
// Faults a test build can inject into a run, for the soak (tools/soak) and
// the "nothing lost" tests: `hsim run --test-fault SPEC` (repeatable).
//
//   nan@T                          the helicopter's rotor speed becomes NaN
//                                  at simulated time T s (a model's crash)
//   overrun@T:TASK:RELEASES:MS     from simulated time T s, TASK (a name of
//                                  tasks/schedule.hpp) burns MS ms of CPU in
//                                  each of its next RELEASES releases, after
//                                  its own step (an overrun storm)
//
// Compiled in only where HSIM_TEST_HOOKS is 1 (the test trees; the
// `scripts/dev run` release build has HSIM_BUILD_TESTS=OFF, hence no hooks:
// its `hsim run` does not know the option and no task carries the code).
#include <array>
#include <cstdint>
#include <string>
#include <string_view>

#include "flight/test_hooks.hpp"
#include "rt/executive.hpp"
#include "tasks/schedule.hpp"

namespace hsim::tasks {

using flight::kTestHooks;

struct OverrunStorm {
  TaskId task = TaskId::kDynamics;
  double at_s = -1.0;  // < 0: none
  std::uint32_t releases = 0;
  double burn_ms = 0.0;
};

struct TestFaults {
  double nan_at_s = -1.0;  // < 0: none
  static constexpr std::size_t kMaxStorms = 8;
  std::array<OverrunStorm, kMaxStorms> storms{};
  std::size_t storm_count = 0;
  bool any() const noexcept { return nan_at_s >= 0.0 || storm_count > 0; }
};

// Adds one SPEC (the forms above) to `faults`; returns "" or the reason.
std::string parse_test_fault(std::string_view spec, TestFaults& faults);

// Wraps a task of the table: runs it, then burns CPU as the storms on its id
// say. Preallocated; its step allocates nothing.
class StormTask final : public rt::Task {
 public:
  StormTask(rt::Task& inner, TaskId id, const TestFaults& faults) noexcept;
  void step(const rt::TickContext& ctx) noexcept override;

 private:
  rt::Task& inner_;
  std::array<OverrunStorm, TestFaults::kMaxStorms> storms_{};
  std::array<std::uint32_t, TestFaults::kMaxStorms> burnt_{};
  std::size_t count_ = 0;
};

}  // namespace hsim::tasks
