// FlightGear native FDM, version 24. Layout from FlightGear
// src/Network/net_fdm.hxx (class FGNetFDM, public domain), written field by
// field in network byte order; offsets in the comments.
#include <bit>
#include <cmath>
#include <cstring>
#include <numbers>

#include "hal/visual/visual_codec.hpp"
#include "hal/visual/visual_geodesy.hpp"
#include "visual_bytes.hpp"

namespace hsim::hal {

namespace {

// net_fdm.hxx field by field: version, padding; 3 doubles; 6 + 11 + 3 + 2
// floats; num_engines + eng_state[4]; 9 x float[4]; num_tanks + fuel[4];
// num_wheels + wow[3] + 3 x float[3]; cur_time, warp, visibility; 10 floats.
static_assert(kFgNetFdmBytes == 2 * 4 + 3 * 8 + (6 + 11 + 3 + 2) * 4 + (1 + 4) * 4 + 9 * 4 * 4 + (1 + 4) * 4 +
                                    (1 + 3 + 3 * 3) * 4 + 3 * 4 + 10 * 4);
// mpmessages.hxx: T_MsgHdr = 6 x xdr_data_t + char[8]; T_PositionMsg =
// char[96] + time, lag + position[3] (8 bytes each) + 5 x xdr_data_t[3] + pad.
static_assert(kFgMpHeaderBytes == 6 * 4 + kFgMpCallsignBytes);
static_assert(kFgMpPositionBytes == kFgMpModelBytes + 2 * 8 + 3 * 8 + 5 * 3 * 4 + 4);

constexpr double kFtPerM = 1.0 / 0.3048;
constexpr double kKtPerMps = 3600.0 / 1852.0;

class BeWriter {
 public:
  explicit BeWriter(std::byte* p) noexcept : p_(p) {}
  void u32(std::uint32_t v) noexcept {
    bytes::put_be32(p_ + n_, v);
    n_ += 4;
  }
  void i32(std::int32_t v) noexcept { u32(static_cast<std::uint32_t>(v)); }
  void f32(double v) noexcept {
    bytes::put_be_f32(p_ + n_, v);
    n_ += 4;
  }
  void f64(double v) noexcept {
    bytes::put_be_f64(p_ + n_, v);
    n_ += 8;
  }
  std::size_t size() const noexcept { return n_; }

 private:
  std::byte* p_;
  std::size_t n_ = 0;
};

}  // namespace

std::size_t encode_fgnetfdm(const VisualFrame& f, std::span<std::byte, kFgNetFdmBytes> out) noexcept {
  const VisualHeli& h = f.heli;
  const auto v_body = quat_rotate_inverse(h.q_world_body, h.velocity_ned_mps);
  const double speed = std::sqrt(v_body[0] * v_body[0] + v_body[1] * v_body[1] + v_body[2] * v_body[2]);
  const double alpha = speed > 1.0 ? std::atan2(v_body[2], v_body[0]) : 0.0;
  const double beta = speed > 1.0 ? std::asin(v_body[1] / speed) : 0.0;
  // Euler angle rates from body rates (3-2-1 kinematics).
  const double p = h.omega_body_radps[0], q = h.omega_body_radps[1], r = h.omega_body_radps[2];
  const double sphi = std::sin(h.roll_rad), cphi = std::cos(h.roll_rad);
  const double cth = std::cos(h.pitch_rad);
  const double cth_safe = std::fabs(cth) < 1e-6 ? (cth < 0 ? -1e-6 : 1e-6) : cth;
  const double phidot = p + (q * sphi + r * cphi) * std::tan(h.pitch_rad);
  const double thetadot = q * cphi - r * sphi;
  const double psidot = (q * sphi + r * cphi) / cth_safe;
  const double rotor_rpm = h.rotor_omega_radps * 60.0 / (2.0 * std::numbers::pi);

  BeWriter w(out.data());
  w.u32(kFgNetFdmVersion);                         // 0 version
  w.u32(0);                                        // 4 padding
  w.f64(h.longitude_rad);                          // 8
  w.f64(h.latitude_rad);                           // 16
  w.f64(h.altitude_m);                             // 24
  w.f32(f.hud.radar_height_m);                     // 32 agl
  w.f32(h.roll_rad);                               // 36 phi
  w.f32(h.pitch_rad);                              // 40 theta
  w.f32(h.yaw_rad);                                // 44 psi
  w.f32(alpha);                                    // 48
  w.f32(beta);                                     // 52
  w.f32(phidot);                                   // 56
  w.f32(thetadot);                                 // 60
  w.f32(psidot);                                   // 64
  w.f32(f.hud.airspeed_mps * kKtPerMps);           // 68 vcas (kt)
  w.f32(-h.velocity_ned_mps[2] * kFtPerM);         // 72 climb_rate (ft/s)
  w.f32(h.velocity_ned_mps[0] * kFtPerM);          // 76 v_north
  w.f32(h.velocity_ned_mps[1] * kFtPerM);          // 80 v_east
  w.f32(h.velocity_ned_mps[2] * kFtPerM);          // 84 v_down
  w.f32(v_body[0] * kFtPerM);                      // 88 v_wind_body_north
  w.f32(v_body[1] * kFtPerM);                      // 92 v_wind_body_east
  w.f32(v_body[2] * kFtPerM);                      // 96 v_wind_body_down
  w.f32(h.specific_force_body_mps2[0] * kFtPerM);  // 100 A_X_pilot
  w.f32(h.specific_force_body_mps2[1] * kFtPerM);  // 104 A_Y_pilot
  w.f32(h.specific_force_body_mps2[2] * kFtPerM);  // 108 A_Z_pilot
  w.f32(0.0);                                      // 112 stall_warning
  w.f32(0.0);                                      // 116 slip_deg
  w.u32(1);                                        // 120 num_engines
  w.u32(2);                                        // 124 eng_state[0]: running
  for (int i = 1; i < 4; ++i) w.u32(0);
  w.f32(rotor_rpm);  // 140 rpm[0]
  for (int i = 1; i < 4; ++i) w.f32(0.0);
  for (int i = 0; i < 5 * 4; ++i) w.f32(0.0);       // 156 fuel_flow, fuel_px, egt, cht, mp_osi [4 each]
  w.f32(static_cast<double>(fg_frame_tag(f.seq)));  // 236 tit[0]: the frame tag FlightGear echoes
  for (int i = 1; i < 4; ++i) w.f32(0.0);
  for (int i = 0; i < 2 * 4; ++i) w.f32(0.0);                       // 252 oil_temp, oil_px [4 each]
  w.u32(0);                                                         // 284 num_tanks
  for (int i = 0; i < 4; ++i) w.f32(0.0);                           // 288 fuel_quantity
  w.u32(3);                                                         // 304 num_wheels
  for (int i = 0; i < 3; ++i) w.u32(h.weight_on_wheels ? 1u : 0u);  // 308 wow
  for (int i = 0; i < 3; ++i) w.f32(1.0);                           // 320 gear_pos (down)
  for (int i = 0; i < 3; ++i) w.f32(0.0);                           // 332 gear_steer
  for (int i = 0; i < 3; ++i) w.f32(0.0);                           // 344 gear_compression
  w.u32(f.utc_s > 0.0 && f.utc_s < 4294967296.0 ? static_cast<std::uint32_t>(f.utc_s) : 0u);  // 356 cur_time
  w.i32(0);                                                                                   // 360 warp
  w.f32(0.0);                                                                                 // 364 visibility
  w.f32(h.cyclic_longitudinal);                                                               // 368 elevator
  w.f32(0.0);                                                                                 // 372 elevator_trim_tab
  w.f32(0.0);                                                                                 // 376 left_flap
  w.f32(0.0);                                                                                 // 380 right_flap
  w.f32(h.cyclic_lateral);                                                                    // 384 left_aileron
  w.f32(-h.cyclic_lateral);                                                                   // 388 right_aileron
  w.f32(h.pedals);                                                                            // 392 rudder
  w.f32(0.0);                                                                                 // 396 nose_wheel
  w.f32(0.0);                                                                                 // 400 speedbrake
  w.f32(0.0);                                                                                 // 404 spoilers
  return w.size();                                                                            // 408
}

bool decode_fgnetfdm_pose(std::span<const std::byte> b, FgNetFdmPose& out) noexcept {
  auto be32 = [&](std::size_t o) {
    std::uint32_t v = 0;
    for (std::size_t i = 0; i < 4; ++i) v = (v << 8) | static_cast<std::uint32_t>(b[o + i]);
    return v;
  };
  auto be64 = [&](std::size_t o) {
    std::uint64_t v = 0;
    for (std::size_t i = 0; i < 8; ++i) v = (v << 8) | static_cast<std::uint64_t>(b[o + i]);
    return v;
  };
  if (b.size() != kFgNetFdmBytes || be32(0) != kFgNetFdmVersion) return false;
  out.longitude_rad = std::bit_cast<double>(be64(8));
  out.latitude_rad = std::bit_cast<double>(be64(16));
  out.altitude_m = std::bit_cast<double>(be64(24));
  out.agl_m = std::bit_cast<float>(be32(32));
  out.phi_rad = std::bit_cast<float>(be32(36));
  out.theta_rad = std::bit_cast<float>(be32(40));
  out.psi_rad = std::bit_cast<float>(be32(44));
  const float tag = std::bit_cast<float>(be32(kFgNetFdmTagOffset));
  out.tag = tag >= 0.0f && tag < static_cast<float>(kFgFrameTagModulus) ? static_cast<std::uint32_t>(tag) : 0u;
  out.cur_time = be32(356);
  return true;
}

bool FgMpIdentity::set(std::string_view callsign_text, std::string_view model_path) noexcept {
  if (callsign_text.size() >= kFgMpCallsignBytes || model_path.size() >= kFgMpModelBytes) return false;
  callsign.fill('\0');
  model.fill('\0');
  std::memcpy(callsign.data(), callsign_text.data(), callsign_text.size());
  std::memcpy(model.data(), model_path.data(), model_path.size());
  return true;
}

// FlightGear multiplayer position message, from FlightGear
// src/MultiPlayer/mpmessages.hxx (T_MsgHdr, T_PositionMsg; XDR big endian).
std::size_t encode_fg_mp_ship(const VisualFrame& f, const FgMpIdentity& id,
                              std::span<std::byte, kFgMpShipBytes> out) noexcept {
  const VisualShip& s = f.ship;
  BeWriter w(out.data());
  // T_MsgHdr
  w.u32(kFgMpMagic);                                                     // 0 Magic
  w.u32(kFgMpVersion);                                                   // 4 Version
  w.u32(kFgMpPosDataId);                                                 // 8 MsgId
  w.u32(static_cast<std::uint32_t>(kFgMpShipBytes));                     // 12 MsgLen
  w.u32(0);                                                              // 16 ReplyAddress (obsolete)
  w.u32(0);                                                              // 20 ReplyPort (obsolete)
  std::memcpy(out.data() + 24, id.callsign.data(), kFgMpCallsignBytes);  // 24 Callsign[8]
  // T_PositionMsg at 32
  std::memcpy(out.data() + 32, id.model.data(), kFgMpModelBytes);  // 32 Model[96]
  BeWriter p(out.data() + 128);
  p.f64(f.sim_time_s);  // 128 time
  p.f64(0.0);           // 136 lag
  const auto ecef = ecef_from_geodetic({s.latitude_rad, s.longitude_rad, s.altitude_m});
  for (double c : ecef) p.f64(c);  // 144 position[3]
  const auto q_ecef_ship = quat_multiply(quat_ecef_from_ned(s.latitude_rad, s.longitude_rad), s.q_world_ship);
  for (double c : quat_angle_axis(q_ecef_ship)) p.f32(c);  // 168 orientation[3]
  const auto v_body = quat_rotate_inverse(s.q_world_ship, s.velocity_ned_mps);
  for (double c : v_body) p.f32(c);  // 180 linearVel[3]
  const auto w_body = quat_rotate_inverse(s.q_world_ship, s.omega_world_radps);
  for (double c : w_body) p.f32(c);        // 192 angularVel[3]
  for (int i = 0; i < 6; ++i) p.f32(0.0);  // 204 linearAccel[3], angularAccel[3]
  p.u32(0);                                // 228 pad
  return 128 + p.size();                   // 232
}

}  // namespace hsim::hal
