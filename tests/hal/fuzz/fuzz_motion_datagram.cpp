// libFuzzer: the motion platform datagram decoders (HSMO command, as
// tools/rig-sim reads it, and status, as hsim's motion link reads it): what
// decodes re-encodes to a datagram that decodes the same.
#include <array>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <span>

#include "hal/motion/motion_frame.hpp"

using namespace hsim::hal;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> in(data, size);
  PlatformStatus st;
  if (decode(in, st)) {
    if (static_cast<unsigned>(st.mode) > static_cast<unsigned>(PlatformMode::kFault)) std::abort();
    std::array<std::uint8_t, PlatformStatus::kSize> out{};
    if (encode(st, out) != PlatformStatus::kSize) std::abort();
    PlatformStatus e;
    if (!decode(out, e) || e.seq != st.seq || e.mode != st.mode || e.command_seq != st.command_seq ||
        e.platform_time_ns != st.platform_time_ns ||
        std::memcmp(e.length_m.data(), st.length_m.data(), sizeof st.length_m) != 0) {
      std::abort();
    }
  }
  MotionDatagram d;
  if (!decode(in, d)) return 0;
  std::array<std::uint8_t, MotionDatagram::kSize> out{};
  if (encode(d, out) != MotionDatagram::kSize) std::abort();
  MotionDatagram e;
  if (!decode(out, e)) std::abort();
  if (e.seq != d.seq || e.state != d.state || e.host_time_ns != d.host_time_ns) std::abort();
  if (std::memcmp(e.pose.data(), d.pose.data(), sizeof d.pose) != 0) std::abort();
  if (std::memcmp(e.length_m.data(), d.length_m.data(), sizeof d.length_m) != 0) std::abort();
  return 0;
}
