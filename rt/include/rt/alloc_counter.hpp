#pragma once
// Counts calls of the global allocation functions while armed (in every
// thread). Link hsim_alloc_counter to use it; it replaces operator new.
// The idea follows Drake's LimitMalloc: a test arms the counter around the
// steady-state periodic path and expects zero.
#include <cstdint>

namespace hsim::rt::alloc_counter {

void arm() noexcept;
void disarm() noexcept;
std::uint64_t allocations() noexcept;    // operator new calls while armed
std::uint64_t deallocations() noexcept;  // operator delete calls while armed
void reset() noexcept;

// RAII helper.
class Scope {
 public:
  Scope() noexcept {
    reset();
    arm();
  }
  ~Scope() { disarm(); }
  Scope(const Scope&) = delete;
  Scope& operator=(const Scope&) = delete;
  std::uint64_t allocations() const noexcept { return alloc_counter::allocations(); }
};

}  // namespace hsim::rt::alloc_counter
