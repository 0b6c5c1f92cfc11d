// X-Plane UDP messages VEHX and DREF. Layouts from "Exchanging Data with
// X-Plane" (Laminar Research; Instructions folder of X-Plane 10, 11, 12):
// a 5-byte prologue (4-letter label and a zero byte), then the tightly packed
// structure in the machine's byte order, which X-Plane's platforms (x86-64,
// arm64) make little endian; hsim writes little endian explicitly.
#include <cmath>
#include <cstring>
#include <numbers>

#include "hal/visual/visual_codec.hpp"
#include "visual_bytes.hpp"

namespace hsim::hal {

// 5-byte prologue + int p + 3 doubles + 3 floats; 5 + float + char[500].
static_assert(kXPlaneVehxBytes == 5 + 4 + 3 * 8 + 3 * 4);
static_assert(kXPlaneDrefBytes == 5 + 4 + kXPlaneDrefPathBytes);

namespace {
constexpr double kDegPerRad = 180.0 / std::numbers::pi;
double heading_deg(double yaw_rad) noexcept {
  double d = yaw_rad * kDegPerRad;
  if (d < 0.0) d += 360.0;
  return d;
}
}  // namespace

std::size_t encode_vehx(const VehxPose& v, std::span<std::byte, kXPlaneVehxBytes> out) noexcept {
  std::byte* p = out.data();
  std::memcpy(p, "VEHX", 4);                                    // 0 label
  p[4] = std::byte{0};                                          // 4 NUL
  bytes::put_le32(p + 5, static_cast<std::uint32_t>(v.index));  // 5 int p
  bytes::put_le_f64(p + 9, v.latitude_deg);                     // 9 dat_lat
  bytes::put_le_f64(p + 17, v.longitude_deg);                   // 17 dat_lon
  bytes::put_le_f64(p + 25, v.elevation_m);                     // 25 dat_ele
  bytes::put_le_f32(p + 33, v.heading_true_deg);                // 33 veh_psi_true
  bytes::put_le_f32(p + 37, v.pitch_deg);                       // 37 veh_the
  bytes::put_le_f32(p + 41, v.roll_deg);                        // 41 veh_phi
  return kXPlaneVehxBytes;                                      // 45
}

VehxPose vehx_heli(const VisualFrame& f) noexcept {
  const VisualHeli& h = f.heli;
  return {0,
          h.latitude_rad * kDegPerRad,
          h.longitude_rad * kDegPerRad,
          h.altitude_m,
          static_cast<float>(heading_deg(h.yaw_rad)),
          static_cast<float>(h.pitch_rad * kDegPerRad),
          static_cast<float>(h.roll_rad * kDegPerRad)};
}

VehxPose vehx_ship(const VisualFrame& f, std::int32_t index) noexcept {
  const VisualShip& s = f.ship;
  return {index,
          s.latitude_rad * kDegPerRad,
          s.longitude_rad * kDegPerRad,
          s.altitude_m,
          static_cast<float>(heading_deg(s.yaw_rad)),
          static_cast<float>(s.pitch_rad * kDegPerRad),
          static_cast<float>(s.roll_rad * kDegPerRad)};
}

std::size_t encode_dref(float value, std::string_view path, std::span<std::byte, kXPlaneDrefBytes> out) noexcept {
  if (path.empty() || path.size() >= kXPlaneDrefPathBytes) return 0;
  std::byte* p = out.data();
  std::memcpy(p, "DREF", 4);        // 0 label
  p[4] = std::byte{0};              // 4 NUL
  bytes::put_le_f32(p + 5, value);  // 5 xflt var
  // 9 xchr dref_path[500]: the path, its NUL, then spaces to the end (the
  // document: "DREF0+(4byte value)+dref_path+0+spaces to complete to 509 bytes").
  std::memcpy(p + 9, path.data(), path.size());
  p[9 + path.size()] = std::byte{0};
  std::memset(p + 9 + path.size() + 1, ' ', kXPlaneDrefPathBytes - path.size() - 1);
  return kXPlaneDrefBytes;
}

void set_dref_value(std::span<std::byte, kXPlaneDrefBytes> packet, float value) noexcept {
  bytes::put_le_f32(packet.data() + 5, value);
}

}  // namespace hsim::hal
