// hsim-visual version 2: the layout is docs/hsim-visual.md; the offsets in
// the comments are that document's table.
#include <cstring>

#include "hal/visual/visual_codec.hpp"
#include "visual_bytes.hpp"

namespace hsim::hal {

namespace {

using bytes::LeReader;
using bytes::LeWriter;
constexpr std::uint32_t kFlagWeightOnWheels = 1u << 0;

// docs/hsim-visual.md: 8-byte header, 5 u64/f64 identification fields, 6 i64
// timestamps, 2 u32, 37 f64 helicopter, 25 f64 ship and deck, 9 f64 HUD, 2 u32;
// version 2 adds the f64 UTC.
static_assert(kHsimVisualBytes == 8 + 5 * 8 + 6 * 8 + 2 * 4 + 37 * 8 + 25 * 8 + 9 * 8 + 2 * 4 + 8);
static_assert(kHsimVisualSendTimeOffset == 8 + 5 * 8 + 5 * 8);

}  // namespace

std::size_t encode_hsim_visual(const VisualFrame& f, std::span<std::byte, kHsimVisualBytes> out) noexcept {
  std::memcpy(out.data(), kHsimVisualMagic.data(), 4);  // 0 magic "HSVF"
  LeWriter w(out.data() + 4);
  // offsets below count from the start of the datagram (writer starts at 4)
  w.u16(kHsimVisualVersion);                            // 4 version
  w.u16(static_cast<std::uint16_t>(kHsimVisualBytes));  // 6 length
  w.u64(f.seq);                                         // 8
  w.u64(f.tick);                                        // 16
  w.f64(f.sim_time_s);                                  // 24
  w.u64(f.inceptor_seq);                                // 32
  w.u64(f.inceptor_first_tick);                         // 40
  w.i64(f.t.inceptor_rx_ns);                            // 48
  w.i64(f.t.dynamics_read_ns);                          // 56
  w.i64(f.t.dynamics_cpu_ns);                           // 64
  w.i64(f.t.dynamics_end_ns);                           // 72
  w.i64(f.t.visual_start_ns);                           // 80
  w.i64(f.t.visual_send_ns);                            // 88
  const VisualHeli& h = f.heli;
  w.u32(h.weight_on_wheels ? kFlagWeightOnWheels : 0u);  // 96 flags
  w.u32(h.blade_count);                                  // 100
  w.f64(h.latitude_rad);                                 // 104
  w.f64(h.longitude_rad);                                // 112
  w.f64(h.altitude_m);                                   // 120
  w.f64s(h.position_ned_m);                              // 128
  w.f64s(h.q_world_body);                                // 152
  w.f64(h.roll_rad);                                     // 184
  w.f64(h.pitch_rad);                                    // 192
  w.f64(h.yaw_rad);                                      // 200
  w.f64s(h.velocity_ned_mps);                            // 208
  w.f64s(h.omega_body_radps);                            // 232
  w.f64s(h.specific_force_body_mps2);                    // 256
  w.f64(h.rotor_azimuth_rad);                            // 280
  w.f64(h.rotor_omega_radps);                            // 288
  w.f64(h.tail_rotor_azimuth_rad);                       // 296
  w.f64s(h.blade_flap_rad);                              // 304
  w.f64(h.collective);                                   // 368
  w.f64(h.cyclic_longitudinal);                          // 376
  w.f64(h.cyclic_lateral);                               // 384
  w.f64(h.pedals);                                       // 392
  const VisualShip& s = f.ship;
  w.f64(s.latitude_rad);            // 400
  w.f64(s.longitude_rad);           // 408
  w.f64(s.altitude_m);              // 416
  w.f64s(s.position_ned_m);         // 424
  w.f64s(s.q_world_ship);           // 448
  w.f64(s.roll_rad);                // 480
  w.f64(s.pitch_rad);               // 488
  w.f64(s.yaw_rad);                 // 496
  w.f64s(s.velocity_ned_mps);       // 504
  w.f64s(s.omega_world_radps);      // 528
  w.f64s(s.spot_position_ned_m);    // 552
  w.f64s(s.spot_velocity_ned_mps);  // 576
  const VisualHud& u = f.hud;
  w.f64(u.airspeed_mps);                             // 600
  w.f64(u.radar_height_m);                           // 608
  w.f64(u.vertical_speed_mps);                       // 616
  w.f64(u.torque_fraction);                          // 624
  w.f64(u.deck_roll_rad);                            // 632
  w.f64(u.deck_pitch_rad);                           // 640
  w.f64(u.landing_period_remaining_s);               // 648
  w.f64(u.distance_to_spot_m);                       // 656
  w.f64(u.bearing_to_spot_rad);                      // 664
  w.u32(static_cast<std::uint32_t>(u.landing_cue));  // 672
  w.u32(0);                                          // 676 reserved
  w.f64(f.utc_s);                                    // 680 (version 2)
  return 4 + w.size();                               // 688
}

void set_hsim_visual_send_time(std::span<std::byte, kHsimVisualBytes> packet, std::int64_t t_ns) noexcept {
  bytes::put_le64(packet.data() + kHsimVisualSendTimeOffset, static_cast<std::uint64_t>(t_ns));
}

const char* to_string(HsimDecodeStatus s) noexcept {
  switch (s) {
    case HsimDecodeStatus::kOk: return "ok";
    case HsimDecodeStatus::kTooShort: return "datagram shorter than the 8-byte header";
    case HsimDecodeStatus::kBadMagic: return "magic is not HSVF";
    case HsimDecodeStatus::kBadVersion: return "unsupported version";
    case HsimDecodeStatus::kBadLength: return "length field does not match the datagram or the version";
  }
  return "?";
}

HsimDecodeStatus decode_hsim_visual(std::span<const std::byte> d, VisualFrame& f) noexcept {
  if (d.size() < 8) return HsimDecodeStatus::kTooShort;
  if (std::memcmp(d.data(), kHsimVisualMagic.data(), 4) != 0) return HsimDecodeStatus::kBadMagic;
  LeReader r(d.data());
  r.skip(4);
  if (r.u16() != kHsimVisualVersion) return HsimDecodeStatus::kBadVersion;
  const std::uint16_t length = r.u16();
  if (length != kHsimVisualBytes || d.size() != kHsimVisualBytes) return HsimDecodeStatus::kBadLength;
  f.seq = r.u64();
  f.tick = r.u64();
  f.sim_time_s = r.f64();
  f.inceptor_seq = r.u64();
  f.inceptor_first_tick = r.u64();
  f.t.inceptor_rx_ns = r.i64();
  f.t.dynamics_read_ns = r.i64();
  f.t.dynamics_cpu_ns = r.i64();
  f.t.dynamics_end_ns = r.i64();
  f.t.visual_start_ns = r.i64();
  f.t.visual_send_ns = r.i64();
  VisualHeli& h = f.heli;
  h.weight_on_wheels = (r.u32() & kFlagWeightOnWheels) != 0;
  h.blade_count = r.u32();
  h.latitude_rad = r.f64();
  h.longitude_rad = r.f64();
  h.altitude_m = r.f64();
  r.f64s(h.position_ned_m);
  r.f64s(h.q_world_body);
  h.roll_rad = r.f64();
  h.pitch_rad = r.f64();
  h.yaw_rad = r.f64();
  r.f64s(h.velocity_ned_mps);
  r.f64s(h.omega_body_radps);
  r.f64s(h.specific_force_body_mps2);
  h.rotor_azimuth_rad = r.f64();
  h.rotor_omega_radps = r.f64();
  h.tail_rotor_azimuth_rad = r.f64();
  r.f64s(h.blade_flap_rad);
  h.collective = r.f64();
  h.cyclic_longitudinal = r.f64();
  h.cyclic_lateral = r.f64();
  h.pedals = r.f64();
  VisualShip& s = f.ship;
  s.latitude_rad = r.f64();
  s.longitude_rad = r.f64();
  s.altitude_m = r.f64();
  r.f64s(s.position_ned_m);
  r.f64s(s.q_world_ship);
  s.roll_rad = r.f64();
  s.pitch_rad = r.f64();
  s.yaw_rad = r.f64();
  r.f64s(s.velocity_ned_mps);
  r.f64s(s.omega_world_radps);
  r.f64s(s.spot_position_ned_m);
  r.f64s(s.spot_velocity_ned_mps);
  VisualHud& u = f.hud;
  u.airspeed_mps = r.f64();
  u.radar_height_m = r.f64();
  u.vertical_speed_mps = r.f64();
  u.torque_fraction = r.f64();
  u.deck_roll_rad = r.f64();
  u.deck_pitch_rad = r.f64();
  u.landing_period_remaining_s = r.f64();
  u.distance_to_spot_m = r.f64();
  u.bearing_to_spot_rad = r.f64();
  const std::uint32_t cue = r.u32();
  u.landing_cue = cue <= 3 ? static_cast<LandingCue>(cue) : LandingCue::kUnavailable;
  r.u32();  // reserved
  f.utc_s = r.f64();
  return HsimDecodeStatus::kOk;
}

}  // namespace hsim::hal
