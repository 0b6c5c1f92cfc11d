// libFuzzer: recorded evdev streams (evemu text) through the evdev decoder.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <string>

#include "hal/inceptors/evdev_decoder.hpp"

using namespace hsim::hal;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  EvdevEvent e;
  parse_evemu_event_line(text, e);
  std::istringstream in(text);
  EvdevRecording rec;
  try {
    rec = parse_evemu(in, "fuzz");
  } catch (const std::runtime_error&) {
    return 0;
  }
  DeviceSpec spec;
  spec.kind = DeviceKind::kReplayEvdev;
  AxisBinding a;
  a.axis = Axis::kCyclicX;
  a.input = 0;
  spec.axes.push_back(a);
  AxisBinding c;
  c.axis = Axis::kCollective;
  c.input = 2;
  c.cal.centred = false;
  spec.axes.push_back(c);
  ButtonBinding b;
  b.input = 0x120;
  spec.buttons.push_back(b);
  EvdevDecoder dec(spec);
  for (const auto& x : rec.abs) dec.set_abs_range(x.code, x.min, x.max);
  SourceOutput out;
  SourceCounters cnt;
  for (const EvdevEvent& ev : rec.events) dec.handle(ev, out, cnt);
  for (std::size_t k = 0; k < kAxisCount; ++k) {
    if (!out.axes[k].fresh) continue;
    const float v = out.axes[k].value;
    if (!std::isfinite(v) || v < axis_min(static_cast<Axis>(k)) || v > axis_max(static_cast<Axis>(k))) std::abort();
  }
  return 0;
}
