// libFuzzer: the UDP inceptor datagram decoder.
#include <cmath>
#include <cstdint>
#include <cstdlib>

#include "hal/inceptors/udp_inceptor_datagram.hpp"

using namespace hsim::hal;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  UdpInceptorDatagram d;
  if (decode_udp_inceptor(data, size, d) != DecodeResult::kOk) return 0;
  for (std::size_t a = 0; a < kAxisCount; ++a) {
    const float v = d.axes[a];
    if (!std::isfinite(v) || v < axis_min(static_cast<Axis>(a)) || v > axis_max(static_cast<Axis>(a))) std::abort();
  }
  std::uint8_t buf[kUdpInceptorBytes];
  encode_udp_inceptor(d, buf);
  UdpInceptorDatagram e;
  if (decode_udp_inceptor(buf, sizeof buf, e) != DecodeResult::kOk || e.sequence != d.sequence) std::abort();
  return 0;
}
