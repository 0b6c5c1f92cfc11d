// libFuzzer: what arrives on the viewer's ports (viewer/src/link.cpp,
// viewer/src/view.cpp). Any bytes give a verdict, never a crash or a read
// past their end; what the link accepts is finite where the viewer draws it.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "viewer/link.hpp"
#include "viewer/view.hpp"

using namespace hsim;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto* p = reinterpret_cast<const std::byte*>(data);
  static viewer::Link link("127.0.0.1", 0);
  link.accept(p, size, static_cast<std::int64_t>(size) * 1000);
  const hal::VisualScene& s = link.scene();
  if (link.has_scene() &&
      (!std::isfinite(s.heli.rotor_radius_m) || s.heli.blade_count > 8 || s.scenario.back() != '\0')) {
    std::abort();
  }
  viewer::HeadPose pose;
  if (viewer::decode_opentrack(p, size, pose) &&
      (size != 48 || !std::isfinite(pose.yaw_deg) || std::abs(pose.x_cm) > 100.0)) {
    std::abort();
  }
  return 0;
}
