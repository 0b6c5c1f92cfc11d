#pragma once
// What an instructor's station (app/ios) changes in a running simulation,
// and how it reaches the tasks.
//
//   IOS thread --IosCommand--> commands ring --> dynamics task (start of its step)
//                                                  | applies it, or plans a freeze/run in the SimClock
//   app (events.jsonl, summary.json) <--applied ring--+
//
// Freeze: the model tasks (dynamics, sas, autopilot) hold while the rig and
// output tasks run on (the visual system keeps the frozen picture, the motion
// platform parks, the control loader centres). The executive keeps its
// releases; a frozen model task's job does nothing, so frozen time is not a
// miss. Simulated time is the executive's tick minus the frozen ticks: a
// freeze and its resume take effect on ticks that are multiples of
// SimClock::kPhase (the least common multiple of the model tasks' divisors),
// so the simulated tick keeps each model task's phase, and at least
// SimClock::kLead ticks after the dynamics task decided them, so a task that
// runs behind the dynamics task sees the same plan for its own tick.
#include <array>
#include <atomic>
#include <cstdint>

#include <type_traits>

#include "flight/commands.hpp"
#include "rt/executive.hpp"
#include "rt/latest.hpp"
#include "rt/ring.hpp"
#include "tasks/schedule.hpp"
#include "ship/ship_model.hpp"

namespace hsim::tasks {

// The commands and what they carry are the flight's (flight/commands.hpp).
using flight::AfcsBits;
using flight::AfcsModeName;
using flight::Failure;
using flight::FailureState;
using flight::IosApplied;
using flight::IosCommand;
using flight::IosCommandKind;
using flight::IosPayload;
using flight::kAfcsModeNames;
using flight::Restart;
using flight::to_string;
namespace cmd = flight::cmd;
using enum flight::AfcsBits;

// A model task that starts again from a Restart.
class Restartable {
 public:
  virtual ~Restartable() = default;
  virtual void restart(const Restart& r) noexcept = 0;
};

class SimClock {
 public:
  static constexpr std::uint64_t kPhase = kModelPhase;  // lcm of the model tasks' divisors (tasks/schedule.hpp)
  static constexpr std::uint64_t kLead = 16;            // ticks between the decision and the boundary, at least

  struct Phase {
    bool frozen = false;
    std::uint64_t sim_tick = 0;  // running: the tick to simulate; frozen: the next one to simulate
    std::uint32_t restarts = 0;  // restarts in force from this tick (each model task restarts when it changes)
  };

  SimClock() noexcept;

  // The dynamics task only, at executive tick k: freeze (or run) from the
  // first boundary after k + kLead. Returns that boundary; no change (and the
  // planned boundary) if the clock is already (or already planned to be) so.
  std::uint64_t plan(bool freeze, std::uint64_t k, bool* changed) noexcept;
  // The dynamics task only: a restart from the first boundary after
  // k + kLead (frozen or running as before). Returns that boundary.
  std::uint64_t plan_restart(std::uint64_t k) noexcept;
  // Any thread: the clock at executive tick k (lock-free).
  Phase at(std::uint64_t k) const noexcept;
  // The state the plan ends in (what the last freeze or run asked for).
  bool planned_frozen() const noexcept;
  // Ticks frozen before executive tick k.
  std::uint64_t frozen_ticks(std::uint64_t k) const noexcept;

 private:
  struct Boundary {
    std::uint64_t tick = 0;      // executive tick from which
    bool frozen = false;         // the clock is frozen (or runs)
    std::uint64_t offset = 0;    // ticks frozen before `tick`
    std::uint32_t restarts = 0;  // restarts planned up to this boundary
  };
  std::uint64_t add(bool freeze, std::uint32_t restarts, std::uint64_t k) noexcept;
  // The newest boundary planned (the writer's copy), null before the first.
  const Boundary* last() const noexcept { return plan_.count == 0 ? nullptr : &plan_.b[(plan_.count - 1) % kKept]; }
  static constexpr std::size_t kKept = 16;  // the newest boundaries: a task lags fewer than 16 freezes
  struct Plan {
    std::array<Boundary, kKept> b{};
    std::uint64_t count = 0;  // boundaries ever planned
  };
  static Phase phase_of(const Plan& p, std::uint64_t k) noexcept;
  Plan plan_;                // the writer's copy
  rt::Latest<Plan> latest_;  // what readers see
};

// The new sea of a kSea command, one change at a time: the IOS fills the
// components off the periodic path and offers them under the command's seq;
// the dynamics task takes them (the ship swaps them in: the slot is left
// holding the model's spare, ship::ShipModel::begin_sea_change) and gives
// the slot back when the change is over.
class SeaHandoff {
 public:
  // The IOS: the components to fill, or null while a change is offered or running.
  ship::SeaComponents* begin_fill() noexcept {
    int s = kFree;
    return state_.compare_exchange_strong(s, kFilling, std::memory_order_acq_rel) ? &set_ : nullptr;
  }
  void offer(std::uint32_t seq) noexcept {
    seq_ = seq;
    state_.store(kReady, std::memory_order_release);
  }
  void withdraw() noexcept { state_.store(kFree, std::memory_order_release); }  // not offered after all
  // The dynamics task: the components offered under `seq`, or null.
  ship::SeaComponents* take(std::uint32_t seq) noexcept {
    if (state_.load(std::memory_order_acquire) != kReady || seq_ != seq) return nullptr;
    state_.store(kInUse, std::memory_order_relaxed);
    return &set_;
  }
  void give_back() noexcept { state_.store(kFree, std::memory_order_release); }
  bool busy() const noexcept { return state_.load(std::memory_order_acquire) != kFree; }

 private:
  enum : int { kFree, kFilling, kReady, kInUse };
  std::atomic<int> state_{kFree};
  std::uint32_t seq_ = 0;  // written before kReady is released
  ship::SeaComponents set_;
};

// The queue in, the record out. Single producer each way: the IOS pushes
// from one thread at a time (it serialises its HTTP threads), the dynamics
// task pushes what it applied.
struct InstructorLink {
  rt::Ring<IosCommand, 64> commands;
  rt::Ring<IosApplied, 256> applied;
  SimClock clock;
  // Written by the IOS (one at a time) before it queues the kRestart command
  // with the same seq; read by the model tasks at the restart's boundary.
  rt::Latest<Restart> restart;
  SeaHandoff sea;
};

// A model task that holds while the clock is frozen, otherwise runs on the
// simulated tick, and starts again from the IOS's Restart at a restart's
// boundary (on its own thread, before its first step from there).
class FrozenGate final : public rt::Task {
 public:
  FrozenGate(rt::Task& inner, Restartable* restartable, const InstructorLink& link) noexcept
      : inner_(inner), restartable_(restartable), link_(link) {}
  void step(const rt::TickContext& ctx) noexcept override {
    const SimClock::Phase p = link_.clock.at(ctx.tick);
    if (p.restarts != restarts_) {
      restarts_ = p.restarts;
      Restart r;
      link_.restart.read(r);
      if (restartable_ != nullptr) restartable_->restart(r);
    }
    if (p.frozen) return;
    rt::TickContext c = ctx;
    c.tick = p.sim_tick;
    inner_.step(c);
  }

 private:
  rt::Task& inner_;
  Restartable* restartable_;
  const InstructorLink& link_;
  std::uint32_t restarts_ = 0;
};

}  // namespace hsim::tasks
