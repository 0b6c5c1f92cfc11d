#pragma once
// Socket receive timestamps (SO_TIMESTAMPNS, SO_TIMESTAMPING software) are
// on CLOCK_REALTIME; everything in hsim is on CLOCK_MONOTONIC. The offset
// between the two is measured by bracketing a MONOTONIC read with two
// REALTIME reads and taking the midpoint (error: half the bracket, well
// under a microsecond). A step of the wall clock (NTP, settimeofday) between
// the packet's arrival and the conversion shows up as an error of the step's
// size; slewing does not matter at these intervals.
#include <ctime>

#include "rt/time.hpp"

namespace hsim::hal {

inline rt::Nanos realtime_minus_monotonic_ns() noexcept {
  timespec r0{};
  timespec m{};
  timespec r1{};
  clock_gettime(CLOCK_REALTIME, &r0);
  clock_gettime(CLOCK_MONOTONIC, &m);
  clock_gettime(CLOCK_REALTIME, &r1);
  const rt::Nanos r = rt::to_nanos(r0) + (rt::to_nanos(r1) - rt::to_nanos(r0)) / 2;
  return r - rt::to_nanos(m);
}

inline rt::Nanos realtime_to_monotonic(const timespec& ts, rt::Nanos offset_ns) noexcept {
  return rt::to_nanos(ts) - offset_ns;
}

}  // namespace hsim::hal
