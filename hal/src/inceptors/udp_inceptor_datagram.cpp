#include "hal/inceptors/udp_inceptor_datagram.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>

namespace hsim::hal {

namespace {
template <typename T>
T get_le(const std::uint8_t* p) noexcept {
  using U = std::conditional_t<sizeof(T) == 8, std::uint64_t,
                               std::conditional_t<sizeof(T) == 4, std::uint32_t, std::uint16_t>>;
  U u = 0;
  for (std::size_t i = 0; i < sizeof(T); ++i) u = static_cast<U>(u | (static_cast<U>(p[i]) << (8 * i)));
  return std::bit_cast<T>(u);
}
template <typename T>
void put_le(std::uint8_t* p, T v) noexcept {
  using U = std::conditional_t<sizeof(T) == 8, std::uint64_t,
                               std::conditional_t<sizeof(T) == 4, std::uint32_t, std::uint16_t>>;
  const U u = std::bit_cast<U>(v);
  for (std::size_t i = 0; i < sizeof(T); ++i) p[i] = static_cast<std::uint8_t>(u >> (8 * i));
}
constexpr std::uint8_t kMagic[4] = {'H', 'S', 'I', 'N'};
}  // namespace

DecodeResult decode_udp_inceptor(const std::uint8_t* data, std::size_t len, UdpInceptorDatagram& out) noexcept {
  if (data == nullptr || len != kUdpInceptorBytes) return DecodeResult::kWrongLength;
  if (std::memcmp(data, kMagic, 4) != 0) return DecodeResult::kWrongType;
  if (get_le<std::uint16_t>(data + 4) != kUdpInceptorVersion) return DecodeResult::kWrongType;
  if (get_le<std::uint16_t>(data + 6) != kUdpInceptorBytes) return DecodeResult::kWrongType;
  if (get_le<std::uint32_t>(data + 52) != 0) return DecodeResult::kWrongType;
  UdpInceptorDatagram d;
  d.sequence = get_le<std::uint32_t>(data + 8);
  d.valid_mask = get_le<std::uint32_t>(data + 12);
  if ((d.valid_mask & ~(0xFu | kUdpValidButtons)) != 0) return DecodeResult::kWrongType;
  d.send_time_ns = get_le<std::int64_t>(data + 16);
  for (std::size_t i = 0; i < kAxisCount; ++i) {
    float v = get_le<float>(data + 24 + 4 * i);
    if ((d.valid_mask & (1u << i)) != 0) {
      if (!std::isfinite(v)) return DecodeResult::kNonFinite;
      const Axis a = static_cast<Axis>(i);
      if (v < axis_min(a) - 1e-3 || v > axis_max(a) + 1e-3) return DecodeResult::kOutOfRange;
      v = std::clamp(v, static_cast<float>(axis_min(a)), static_cast<float>(axis_max(a)));
    } else {
      v = 0.0f;
    }
    d.axes[i] = v;
  }
  d.buttons = get_le<std::uint64_t>(data + 40);
  if ((d.buttons >> kButtonCount) != 0 && (d.valid_mask & kUdpValidButtons) != 0) return DecodeResult::kOutOfRange;
  d.period_us = get_le<std::uint32_t>(data + 48);
  out = d;
  return DecodeResult::kOk;
}

void encode_udp_inceptor(const UdpInceptorDatagram& d, std::uint8_t (&buf)[kUdpInceptorBytes]) noexcept {
  std::memset(buf, 0, sizeof buf);
  std::memcpy(buf, kMagic, 4);
  put_le<std::uint16_t>(buf + 4, kUdpInceptorVersion);
  put_le<std::uint16_t>(buf + 6, static_cast<std::uint16_t>(kUdpInceptorBytes));
  put_le<std::uint32_t>(buf + 8, d.sequence);
  put_le<std::uint32_t>(buf + 12, d.valid_mask);
  put_le<std::int64_t>(buf + 16, d.send_time_ns);
  for (std::size_t i = 0; i < kAxisCount; ++i) put_le<float>(buf + 24 + 4 * i, d.axes[i]);
  put_le<std::uint64_t>(buf + 40, d.buttons);
  put_le<std::uint32_t>(buf + 48, d.period_us);
}

}  // namespace hsim::hal
