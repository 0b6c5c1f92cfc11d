#include "tasks/instructor.hpp"

namespace hsim::tasks {

SimClock::SimClock() noexcept { latest_.publish(plan_); }

SimClock::Phase SimClock::phase_of(const Plan& p, std::uint64_t k) noexcept {
  if (p.count == 0) return {false, k};
  // The newest boundary at or before k (the oldest kept if k is before all).
  const std::uint64_t kept = p.count < kKept ? p.count : kKept;
  const Boundary* found = &p.b[(p.count - kept) % kKept];
  for (std::uint64_t i = 0; i < kept; ++i) {
    const Boundary& b = p.b[(p.count - 1 - i) % kKept];
    if (b.tick <= k) {
      found = &b;
      break;
    }
  }
  if (found->tick > k) return {false, k, 0};  // before the first boundary
  if (found->frozen) return {true, found->tick - found->offset, found->restarts};
  return {false, k - found->offset, found->restarts};
}

SimClock::Phase SimClock::at(std::uint64_t k) const noexcept {
  Plan p;
  latest_.read(p);
  return phase_of(p, k);
}

bool SimClock::planned_frozen() const noexcept {
  Plan p;
  latest_.read(p);
  return p.count != 0 && p.b[(p.count - 1) % kKept].frozen;
}

std::uint64_t SimClock::frozen_ticks(std::uint64_t k) const noexcept {
  Plan p;
  latest_.read(p);
  const Phase ph = phase_of(p, k);
  return k - ph.sim_tick;
}

std::uint64_t SimClock::plan(bool freeze, std::uint64_t k, bool* changed) noexcept {
  const Boundary* last = this->last();
  const bool frozen_now = last != nullptr && last->frozen;
  if (frozen_now == freeze) {
    if (changed != nullptr) *changed = false;
    return last != nullptr ? last->tick : 0;
  }
  if (changed != nullptr) *changed = true;
  return add(freeze, last != nullptr ? last->restarts : 0, k);
}

std::uint64_t SimClock::plan_restart(std::uint64_t k) noexcept {
  const Boundary* last = this->last();
  return add(last != nullptr && last->frozen, (last != nullptr ? last->restarts : 0) + 1, k);
}

std::uint64_t SimClock::add(bool freeze, std::uint32_t restarts, std::uint64_t k) noexcept {
  const Boundary* last = this->last();
  // The first multiple of kPhase at or after k + kLead, and after the last boundary.
  std::uint64_t t = (k + kLead + kPhase - 1) / kPhase * kPhase;
  if (last != nullptr && t <= last->tick) t = last->tick + kPhase;
  Boundary nb;
  nb.tick = t;
  nb.frozen = freeze;
  nb.restarts = restarts;
  // Ticks frozen before t: those before the last boundary, plus the interval
  // it opened if that was a freeze.
  nb.offset = last == nullptr ? 0 : last->offset + (last->frozen ? t - last->tick : 0);
  plan_.b[plan_.count % kKept] = nb;
  ++plan_.count;
  latest_.publish(plan_);
  return t;
}

}  // namespace hsim::tasks
