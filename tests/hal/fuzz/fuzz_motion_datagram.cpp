// libFuzzer: the motion platform datagram (HSMO) decoder, as tools/rig-sim
// reads it: what decodes re-encodes to a datagram that decodes the same.
#include <array>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <span>

#include "hal/motion_frame.hpp"

using namespace hsim::hal;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  MotionDatagram d;
  if (!decode(std::span<const std::uint8_t>(data, size), d)) return 0;
  std::array<std::uint8_t, MotionDatagram::kSize> out{};
  if (encode(d, out) != MotionDatagram::kSize) std::abort();
  MotionDatagram e;
  if (!decode(out, e)) std::abort();
  if (e.seq != d.seq || e.state != d.state || e.host_time_ns != d.host_time_ns) std::abort();
  if (std::memcmp(e.pose.data(), d.pose.data(), sizeof d.pose) != 0) std::abort();
  if (std::memcmp(e.length_m.data(), d.length_m.data(), sizeof d.length_m) != 0) std::abort();
  return 0;
}
