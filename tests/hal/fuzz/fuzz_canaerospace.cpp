// libFuzzer: CANaerospace frames through the device decoder (node filter,
// message codes, rate limit, bindings). Nothing non-finite or out of range
// may come out.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "hal/inceptors/can_decoder.hpp"

using namespace hsim::hal;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const DeviceSpec spec = [] {
    DeviceSpec d;
    d.kind = DeviceKind::kCan;
    d.period_ms = 10.0;
    add_default_bindings(d);
    return d;
  }();
  CanDeviceDecoder dec(spec);
  SourceOutput out;
  SourceCounters c;
  std::int64_t t = 0;
  // Each record: 2 bytes id, 1 byte flags/len, 1 byte time step, payload.
  while (size >= 4) {
    CanFrame f;
    f.id = 400u + (data[0] % 8u) + ((data[1] & 1u) != 0 ? 0x100u : 0u);
    f.rtr = (data[2] & 0x80u) != 0;
    f.error = (data[2] & 0x40u) != 0;
    if (f.error) f.id = data[1];
    f.len = static_cast<std::uint8_t>(data[2] & 0x0Fu);
    if (f.len > 8) f.len = 8;
    t += data[3] * 100'000;
    f.t_kernel_ns = t;
    data += 4;
    size -= 4;
    const std::size_t n = f.len < size ? f.len : size;
    std::memcpy(f.data.data(), data, n);
    data += n;
    size -= n;
    CasMessage m;
    if (decode_canaerospace(f, m) == DecodeResult::kOk && !(std::isfinite(m.value) && std::fabs(m.value) <= 1.0))
      std::abort();
    dec.handle(f, out, c);
  }
  for (std::size_t a = 0; a < kAxisCount; ++a) {
    if (!out.axes[a].fresh) continue;
    const float v = out.axes[a].value;
    if (!std::isfinite(v) || v < axis_min(static_cast<Axis>(a)) || v > axis_max(static_cast<Axis>(a))) std::abort();
  }
  return 0;
}
