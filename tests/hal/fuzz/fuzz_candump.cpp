// libFuzzer: can-utils log lines; a parsed line must format and re-parse to the same frame.
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>
#include <string_view>

#include "hal/inceptors/can_decoder.hpp"

using namespace hsim::hal;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view line(reinterpret_cast<const char*>(data), size);
  CanFrame f;
  std::string iface;
  if (!parse_candump_line(line, f, &iface)) return 0;
  if (f.len > (f.fd ? 64 : 8)) std::abort();
  if (iface.find(' ') != std::string::npos || iface.empty()) return 0;
  CanFrame g;
  const std::string again = format_candump_line(f, iface);
  if (!parse_candump_line(again, g)) std::abort();
  // Sub-microsecond digits are not written back.
  if (g.id != f.id || g.len != f.len || g.extended != f.extended || g.rtr != f.rtr || g.error != f.error ||
      g.t_kernel_ns / 1000 != f.t_kernel_ns / 1000 ||
      (!f.rtr && std::memcmp(g.data.data(), f.data.data(), f.len) != 0)) {
    std::abort();
  }
  return 0;
}
