// libFuzzer: generic CAN signal extraction with fuzzed signal definitions.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "hal/inceptors/can_decoder.hpp"

using namespace hsim::hal;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 6) return 0;
  CanSignal s;
  s.byte_offset = data[0] % 70u;
  s.bit_offset = data[1] % 9u;
  s.width_bits = data[2] % 34u;
  s.big_endian = (data[3] & 1u) != 0;
  s.is_signed = (data[3] & 2u) != 0;
  s.is_float = (data[3] & 4u) != 0;
  s.scale = (data[3] & 8u) != 0 ? 1.0 / 32767.0 : 1.0;
  s.valid_min = -1e6;
  s.valid_max = 1e12;
  CanFrame f;
  f.fd = (data[4] & 1u) != 0;
  f.len = static_cast<std::uint8_t>(data[5] % (f.fd ? 65u : 9u));
  const std::size_t n = std::min<std::size_t>(size - 6, f.len);
  std::memcpy(f.data.data(), data + 6, n);
  double v = 0.0;
  if (decode_signal(s, f, v) == DecodeResult::kOk && !(std::isfinite(v) && v >= s.valid_min && v <= s.valid_max)) {
    std::abort();
  }
  if (s.width_bits >= 1 && s.width_bits <= 32 && s.bit_offset <= 7) {
    CanFrame g;
    encode_signal_raw(s, v >= 0 ? static_cast<std::uint64_t>(std::fmod(v, 4294967296.0)) : 0, g);
  }
  return 0;
}
