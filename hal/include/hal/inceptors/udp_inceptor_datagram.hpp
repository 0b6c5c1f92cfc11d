#pragma once
// The hsim UDP inceptor datagram, version 1 (docs/udp-inceptor.md): 56 bytes,
// little-endian, fixed layout.
//
//   off size type  field
//    0   4   char  magic "HSIN"
//    4   2   u16   version (1)
//    6   2   u16   length (56)
//    8   4   u32   sequence (+1 per datagram, wraps)
//   12   4   u32   valid mask: bit 0..3 axes (cyclic_x, cyclic_y, collective, pedals), bit 8 buttons
//   16   8   i64   send time, ns (sender's CLOCK_MONOTONIC)
//   24  16   f32x4 cyclic_x, cyclic_y [-1, 1], collective [0, 1], pedals [-1, 1]
//   40   8   u64   buttons (bit i = hal::Button(i))
//   48   4   u32   nominal send period, us (0 = unknown)
//   52   4   u32   reserved, must be 0
#include <array>
#include <cstddef>
#include <cstdint>

#include "hal/inceptors/can_decoder.hpp"  // DecodeResult
#include "hal/inceptors/inceptor_sample.hpp"

namespace hsim::hal {

inline constexpr std::size_t kUdpInceptorBytes = 56;
inline constexpr std::uint16_t kUdpInceptorVersion = 1;
inline constexpr std::uint32_t kUdpValidButtons = 1u << 8;

struct UdpInceptorDatagram {
  std::uint32_t sequence = 0;
  std::uint32_t valid_mask = 0;
  std::int64_t send_time_ns = 0;
  std::array<float, kAxisCount> axes{};
  std::uint64_t buttons = 0;
  std::uint32_t period_us = 0;
};

// Rejects a wrong length (kWrongLength), magic, version, length field or
// reserved word (kWrongType), a non-finite axis (kNonFinite) and an axis
// outside its range (kOutOfRange; a margin of 1e-3 is allowed, then clamped).
// Axes whose valid bit is clear are not checked.
DecodeResult decode_udp_inceptor(const std::uint8_t* data, std::size_t len, UdpInceptorDatagram& out) noexcept;
void encode_udp_inceptor(const UdpInceptorDatagram& d, std::uint8_t (&buf)[kUdpInceptorBytes]) noexcept;

}  // namespace hsim::hal
