// libFuzzer: HID report descriptor parsing, then decoding a report with the
// parsed descriptor (first byte: descriptor length share; rest: descriptor + report).
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "hal/inceptors/hidraw_descriptor.hpp"
#include "hal/inceptors/hidraw_source.hpp"

using namespace hsim::hal;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 2) return 0;
  const std::size_t dlen = std::min<std::size_t>(size - 1, static_cast<std::size_t>(data[0]) * 4 + 1);
  const std::uint8_t* desc = data + 1;
  const std::uint8_t* report = desc + dlen;
  const std::size_t rlen = size - 1 - dlen;
  HidReportDescriptor d;
  std::string err;
  if (!parse_hid_descriptor(desc, dlen, d, err)) return 0;
  if (d.fields.size() > kHidMaxFields) std::abort();
  for (const HidField& f : d.fields) {
    std::int32_t v = 0;
    for (std::uint32_t e = 0; e < std::min<std::uint32_t>(f.count, 8); ++e) hid_field_value(d, f, e, report, rlen, v);
  }
  for (std::uint32_t b = 1; b <= 8; ++b) {
    bool pressed = false;
    hid_button_pressed(d, hid_find_button(d, b), report, rlen, pressed);
  }
  // Through the mapper with a binding on the first variable field.
  DeviceSpec spec;
  spec.kind = DeviceKind::kHidraw;
  for (const HidField& f : d.fields) {
    if (!f.is_array) {
      AxisBinding a;
      a.axis = Axis::kPedals;
      a.input = f.usage;
      spec.axes.push_back(a);
      break;
    }
  }
  HidReportMapper m;
  if (m.bind(spec, d, err)) {
    SourceOutput out;
    SourceCounters c;
    m.handle(report, rlen, 1, out, c);
    if (out.axes[3].fresh && !(std::isfinite(out.axes[3].value) && std::fabs(out.axes[3].value) <= 1.0f)) std::abort();
  }
  return 0;
}
