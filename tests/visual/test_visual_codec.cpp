// Golden-packet tests: the encoders against bytes computed from the documented
// layouts with Python's struct module (tests/visual/golden_packets.py, run
// once; its output is pasted below). Sources of the layouts:
//   FGNetFDM v24: FlightGear src/Network/net_fdm.hxx
//   FlightGear multiplayer position: FlightGear src/MultiPlayer/mpmessages.hxx
//   VEHX, DREF: "Exchanging Data with X-Plane" (Laminar Research)
//   hsim-visual v2: docs/hsim-visual.md
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstring>
#include <cstddef>
#include <numbers>
#include <string>

#include "hal/visual/visual_codec.hpp"
#include "hal/visual/visual_geodesy.hpp"

namespace {

using namespace hsim::hal;

constexpr const char* kFgNetFdmHex =
    "0000001800000000bfb657184ae744873febecde5da115a9403e80000000000041b400003c23d70abca3d70a3fc90fdb"
    "bf24bc7dbfa9b4653dcc0050bd4d9be43c9fc49041a3486f409d7af642033bcd40d1f948c09d7af640d1f948c2033bcd"
    "c09d7af63fd1f948bf51f948c200b23a000000000000000000000001000000020000000000000000000000004351e4bf"
    "000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000"
    "000000000000000000000000000000000000000000000000000000000000000000000000000000000000000042280000"
    "000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000"
    "00000000000000000000000000000000000000030000000000000000000000003f8000003f8000003f80000000000000"
    "00000000000000000000000000000000000000006a379a0c00000000000000003dcccccd000000000000000000000000"
    "be4ccccd3e4ccccd3d4ccccd000000000000000000000000";
constexpr const char* kFgMpShipHex =
    "464746530001000100000007000000e800000000000000004652454d4d0000004d6f64656c732f53686970732f667269"
    "676174652e786d6c00000000000000000000000000000000000000000000000000000000000000000000000000000000"
    "000000000000000000000000000000000000000000000000000000000000000040290000000000000000000000000000"
    "414f3a524857c7c4c115d09295ad2b1d41528c28a5ae67d6bf857b81c00f287a3e9d608740c00000000000003dcccccd"
    "3c2dc750bb67b46a0000000000000000000000000000000000000000000000000000000000000000";
constexpr const char* kVehxHex =
    "564548580000000000000000000000494000000000000014c00000000000803e400000b4425dad92bf5dad123f";
constexpr const char* kDrefHex =
    "44524546000000803f73696d2f6f7065726174696f6e2f6f766572726964652f6f766572726964655f706c616e657061"
    "74685b305d00202020202020202020202020202020202020202020202020202020202020202020202020202020202020"
    "202020202020202020202020202020202020202020202020202020202020202020202020202020202020202020202020"
    "202020202020202020202020202020202020202020202020202020202020202020202020202020202020202020202020"
    "202020202020202020202020202020202020202020202020202020202020202020202020202020202020202020202020"
    "202020202020202020202020202020202020202020202020202020202020202020202020202020202020202020202020"
    "202020202020202020202020202020202020202020202020202020202020202020202020202020202020202020202020"
    "202020202020202020202020202020202020202020202020202020202020202020202020202020202020202020202020"
    "202020202020202020202020202020202020202020202020202020202020202020202020202020202020202020202020"
    "202020202020202020202020202020202020202020202020202020202020202020202020202020202020202020202020"
    "2020202020202020202020202020202020202020202020202020202020";
constexpr const char* kHsimVisualHex =
    "485356460200b0022a00000000000000d20400000000000000000000000029400903000000000000ce04000000000000"
    "00ca9a3b0000000040d79d3b00000000f04902000000000080e4a03b00000000d0a7a13b00000000206ba23b00000000"
    "0000000005000000a915a15ddeeceb3f8744e74a1857b6bf0000000000803e40000000000010594000000000004049c0"
    "0000000000803ec0cd3b7f669ea0e63f00000000000000000000000000000000cd3b7f669ea0e63f7b14ae47e17a843f"
    "7b14ae47e17a94bf182d4454fb21f93f00000000000024400000000000000040000000000000f8bf9a9999999999b93f"
    "9a9999999999a9bf7b14ae47e17a943f000000000000e03f000000000000d0bf05a3923a019d23c0000000000000f43f"
    "7b14ae47e1fa354000000000000008407b14ae47e17a843f7b14ae47e17a943fb81e85eb51b89e3f7b14ae47e17aa43f"
    "9a9999999999a93f0000000000000000000000000000000000000000000000009a9999999999e13f9a9999999999b93f"
    "9a9999999999c9bf9a9999999999a93fec51b81e85ebeb3f234a7b832f4cb6bf00000000000000000000000000c07240"
    "00000000000069400000000000000000468d32cf6b90ed3f0000000000000000000000000000000063a9aea6e27dd83f"
    "b81e85eb51b89e3f7b14ae47e17a843f182d4454fb21e93fd96cdfcc76f81040d96cdfcc76f810409a9999999999b93f"
    "7b14ae47e17a843f7b14ae47e17a743f000000000000000000000000001073400000000000a0694000000000000020c0"
    "cdcccccccccc104033333333333311409a9999999999c93f00000000000025400000000000803640000000000000f83f"
    "d7a3703d0ad7e33fb81e85eb51b89e3f7b14ae47e17a843f00000000000012400000000000c06940000000000000f03f"
    "030000000000000000002083e68dda41";

std::string hex(std::span<const std::byte> b) {
  static const char* d = "0123456789abcdef";
  std::string s;
  for (std::byte x : b) {
    s.push_back(d[static_cast<unsigned>(x) >> 4]);
    s.push_back(d[static_cast<unsigned>(x) & 0xf]);
  }
  return s;
}

// Same literals as golden_packets.py.
VisualFrame GoldenFrame() {
  VisualFrame f;
  f.seq = 42;
  f.tick = 1234;
  f.sim_time_s = 12.5;
  f.utc_s = 1782028812.5;  // 2026-06-21T08:00:12.5Z
  f.inceptor_seq = 777;
  f.inceptor_first_tick = 1230;
  f.t = {1'000'000'000, 1'000'200'000, 150'000, 1'000'400'000, 1'000'450'000, 1'000'500'000};
  VisualHeli& h = f.heli;
  h.latitude_rad = 0.8726646259971648;
  h.longitude_rad = -0.08726646259971647;
  h.altitude_m = 30.5;
  h.position_ned_m = {100.25, -50.5, -30.5};
  h.q_world_body = {0.7071067811865476, 0.0, 0.0, 0.7071067811865476};
  h.roll_rad = 0.01;
  h.pitch_rad = -0.02;
  h.yaw_rad = 1.5707963267948966;
  h.velocity_ned_mps = {10.0, 2.0, -1.5};
  h.omega_body_radps = {0.1, -0.05, 0.02};
  h.specific_force_body_mps2 = {0.5, -0.25, -9.80665};
  h.rotor_azimuth_rad = 1.25;
  h.rotor_omega_radps = 21.98;
  h.tail_rotor_azimuth_rad = 3.0;
  h.blade_count = 5;
  h.blade_flap_rad = {0.01, 0.02, 0.03, 0.04, 0.05, 0.0, 0.0, 0.0};
  h.collective = 0.55;
  h.cyclic_longitudinal = 0.1;
  h.cyclic_lateral = -0.2;
  h.pedals = 0.05;
  h.weight_on_wheels = false;
  VisualShip& s = f.ship;
  s.latitude_rad = 0.8725;
  s.longitude_rad = -0.0871;
  s.altitude_m = 0.0;
  s.position_ned_m = {300.0, 200.0, 0.0};
  s.q_world_ship = {0.9238795325112867, 0.0, 0.0, 0.3826834323650898};
  s.roll_rad = 0.03;
  s.pitch_rad = 0.01;
  s.yaw_rad = 0.7853981633974483;
  s.velocity_ned_mps = {4.242640687119285, 4.242640687119285, 0.1};
  s.omega_world_radps = {0.01, 0.005, 0.0};
  s.spot_position_ned_m = {305.0, 205.0, -8.0};
  s.spot_velocity_ned_mps = {4.2, 4.3, 0.2};
  VisualHud& u = f.hud;
  u.airspeed_mps = 10.5;
  u.radar_height_m = 22.5;
  u.vertical_speed_mps = 1.5;
  u.torque_fraction = 0.62;
  u.deck_roll_rad = 0.03;
  u.deck_pitch_rad = 0.01;
  u.landing_cue = LandingCue::kGo;
  u.landing_period_remaining_s = 4.5;
  u.distance_to_spot_m = 206.0;
  u.bearing_to_spot_rad = 1.0;
  return f;
}

TEST(VisualCodec, SizesMatchTheDocumentedLayouts) {
  // net_fdm.hxx: 2 u32 + 3 f64 + 22 f32 + u32 + 4 u32 + 36 f32 + u32 + 4 f32 +
  // u32 + 3 u32 + 9 f32 + 3 x 4 B + 10 f32 = 408 bytes.
  static_assert(kFgNetFdmBytes == 408);
  // mpmessages.hxx: T_MsgHdr 6 x 4 + 8 = 32; T_PositionMsg 96 + 2 x 8 + 3 x 8 + 15 x 4 + 4 = 200.
  static_assert(kFgMpShipBytes == 232);
  // X-Plane: 5 + 4 + 3 x 8 + 3 x 4 = 45; 5 + 4 + 500 = 509.
  static_assert(kXPlaneVehxBytes == 45);
  static_assert(kXPlaneDrefBytes == 509);
  static_assert(kHsimVisualBytes == 688);
  static_assert(kMaxVisualDatagramBytes >= kHsimVisualBytes && kMaxVisualDatagramBytes >= kXPlaneDrefBytes);
}

TEST(VisualCodec, FgNetFdmGolden) {
  std::array<std::byte, kFgNetFdmBytes> b{};
  EXPECT_EQ(encode_fgnetfdm(GoldenFrame(), b), 408u);
  EXPECT_EQ(hex(b), kFgNetFdmHex);
  // FlightGear's receiver checks the version first: big-endian 24.
  EXPECT_EQ(static_cast<unsigned>(b[3]), 24u);
  EXPECT_EQ(static_cast<unsigned>(b[0]), 0u);
  FgNetFdmPose pose;
  ASSERT_TRUE(decode_fgnetfdm_pose(b, pose));
  EXPECT_EQ(pose.latitude_rad, 0.8726646259971648);
  EXPECT_EQ(pose.altitude_m, 30.5);
  EXPECT_EQ(pose.psi_rad, static_cast<float>(1.5707963267948966));
  EXPECT_EQ(pose.agl_m, 22.5f);
  EXPECT_EQ(pose.tag, 42u);               // the frame's seq, which FlightGear echoes
  EXPECT_EQ(pose.cur_time, 1782028812u);  // 2026-06-21T08:00:12Z
  static_assert(fg_frame_tag(42) == 42u && fg_frame_tag((1ull << 24) + 5) == 5u);
  auto v25 = b;
  v25[3] = std::byte{25};  // another version: rejected, as FlightGear's native_fdm.cxx does
  EXPECT_FALSE(decode_fgnetfdm_pose(v25, pose));
  EXPECT_FALSE(decode_fgnetfdm_pose(std::span<const std::byte>(b).first(400), pose));
}

TEST(VisualCodec, FgMultiplayerShipGolden) {
  FgMpIdentity id;
  ASSERT_TRUE(id.set("FREMM", "Models/Ships/frigate.xml"));
  std::array<std::byte, kFgMpShipBytes> b{};
  EXPECT_EQ(encode_fg_mp_ship(GoldenFrame(), id, b), 232u);
  EXPECT_EQ(hex(b), kFgMpShipHex);
  FgMpIdentity bad;
  EXPECT_FALSE(bad.set("TOOLONGNAME", "x"));
}

TEST(VisualCodec, VehxGolden) {
  std::array<std::byte, kXPlaneVehxBytes> b{};
  EXPECT_EQ(encode_vehx(vehx_heli(GoldenFrame()), b), 45u);
  EXPECT_EQ(hex(b), kVehxHex);
}

TEST(VisualCodec, DrefGoldenAndValueRewrite) {
  std::array<std::byte, kXPlaneDrefBytes> b{};
  EXPECT_EQ(encode_dref(1.0f, "sim/operation/override/override_planepath[0]", b), 509u);
  EXPECT_EQ(hex(b), kDrefHex);
  set_dref_value(b, 0.5f);  // 0.5f = 0x3f000000, little endian at offset 5
  EXPECT_EQ(hex(std::span<const std::byte>(b).subspan(5, 4)), "0000003f");
  EXPECT_EQ(hex(std::span<const std::byte>(b).subspan(9)), std::string(kDrefHex).substr(18));
  const std::string too_long(500, 'x');
  EXPECT_EQ(encode_dref(1.0f, too_long, b), 0u);
  EXPECT_EQ(encode_dref(1.0f, "", b), 0u);
}

TEST(VisualCodec, HsimVisualGolden) {
  std::array<std::byte, kHsimVisualBytes> b{};
  EXPECT_EQ(encode_hsim_visual(GoldenFrame(), b), 688u);
  EXPECT_EQ(hex(b), kHsimVisualHex);
}

TEST(VisualCodec, HsimVisualRoundTripsEveryField) {
  const VisualFrame in = GoldenFrame();
  std::array<std::byte, kHsimVisualBytes> b{};
  encode_hsim_visual(in, b);
  VisualFrame out;
  ASSERT_EQ(decode_hsim_visual(b, out), HsimDecodeStatus::kOk);
  std::array<std::byte, kHsimVisualBytes> again{};
  encode_hsim_visual(out, again);
  EXPECT_EQ(hex(again), hex(b));  // every encoded field survived the decoder
  EXPECT_EQ(out.seq, 42u);
  EXPECT_EQ(out.inceptor_first_tick, 1230u);
  EXPECT_EQ(out.t.visual_start_ns, 1'000'450'000);
  EXPECT_EQ(out.heli.blade_count, 5u);
  EXPECT_EQ(out.heli.blade_flap_rad[4], 0.05);
  EXPECT_EQ(out.ship.spot_velocity_ned_mps[1], 4.3);
  EXPECT_EQ(out.hud.landing_cue, LandingCue::kGo);
  EXPECT_EQ(out.utc_s, 1782028812.5);  // version 2
  // The send time the link patches in lands in the decoded frame.
  set_hsim_visual_send_time(b, 123'456'789);
  ASSERT_EQ(decode_hsim_visual(b, out), HsimDecodeStatus::kOk);
  EXPECT_EQ(out.t.visual_send_ns, 123'456'789);
}

TEST(VisualCodec, HsimVisualRejectsForeignDatagrams) {
  std::array<std::byte, kHsimVisualBytes> b{};
  encode_hsim_visual(GoldenFrame(), b);
  VisualFrame out;
  EXPECT_EQ(decode_hsim_visual(std::span<const std::byte>(b).first(7), out), HsimDecodeStatus::kTooShort);
  EXPECT_EQ(decode_hsim_visual(std::span<const std::byte>(b).first(600), out), HsimDecodeStatus::kBadLength);
  auto v1 = b;  // version 1 (680 bytes, no UTC) is not decoded as version 2
  v1[4] = std::byte{1};
  EXPECT_EQ(decode_hsim_visual(v1, out), HsimDecodeStatus::kBadVersion);
  auto v3 = b;
  v3[4] = std::byte{3};
  EXPECT_EQ(decode_hsim_visual(v3, out), HsimDecodeStatus::kBadVersion);
  auto fg = b;
  fg[0] = std::byte{0};
  EXPECT_EQ(decode_hsim_visual(fg, out), HsimDecodeStatus::kBadMagic);
}

TEST(VisualCodec, HsimVisualDecoderSurvivesArbitraryBytes) {
  // Any datagram of any size: a status, never a crash or a read past the end
  // (run under AddressSanitizer in scripts/dev test).
  std::array<std::byte, kHsimVisualBytes + 16> b{};
  std::uint64_t x = 0x9E3779B97F4A7C15ull;
  VisualFrame out;
  int ok = 0;
  for (int round = 0; round < 2000; ++round) {
    for (auto& c : b) {
      x ^= x << 13;
      x ^= x >> 7;
      x ^= x << 17;  // xorshift64
      c = static_cast<std::byte>(x);
    }
    if (round % 2 == 0) {  // half of them with a valid header, so the body is decoded too
      std::memcpy(b.data(), "HSVF", 4);
      b[4] = std::byte{kHsimVisualVersion & 0xff};
      b[5] = std::byte{kHsimVisualVersion >> 8};
      b[6] = std::byte{kHsimVisualBytes & 0xff};
      b[7] = std::byte{kHsimVisualBytes >> 8};
    }
    std::size_t n = static_cast<std::size_t>(x % b.size());
    if (n == kHsimVisualBytes) --n;  // only the rounds below carry the right length
    const auto len = round % 4 == 0 ? kHsimVisualBytes : n;
    ok += decode_hsim_visual(std::span<const std::byte>(b).first(len), out) == HsimDecodeStatus::kOk;
  }
  EXPECT_EQ(ok, 500);  // exactly the valid-header, right-length ones
}

// --- geodesy (closed forms) ---

TEST(VisualGeodesy, EcefOfReferencePoints) {
  // Equator, Greenwich: (a, 0, 0). North pole: (0, 0, b), b = a (1 - f) = 6 356 752.314 m
  // (NIMA TR8350.2 table 3.1 and its derived constants).
  auto e = ecef_from_geodetic({0.0, 0.0, 0.0});
  EXPECT_NEAR(e[0], 6378137.0, 1e-6);
  EXPECT_NEAR(e[1], 0.0, 1e-6);
  EXPECT_NEAR(e[2], 0.0, 1e-6);
  e = ecef_from_geodetic({std::numbers::pi / 2, 0.0, 100.0});
  EXPECT_NEAR(e[0], 0.0, 1e-6);
  EXPECT_NEAR(e[2], 6356752.3142 + 100.0, 1e-3);
}

TEST(VisualGeodesy, FlatEarthUsesTheRadiiOfCurvature) {
  // At the equator R_M = a (1 - e^2) = 6 335 439.327 m, R_N = a.
  const VisualOrigin o{0.0, 0.0, 0.0};
  const Geodetic g = geodetic_from_ned(o, {1000.0, 2000.0, -30.0});
  EXPECT_NEAR(g.latitude_rad, 1000.0 / 6335439.327, 1e-12);
  EXPECT_NEAR(g.longitude_rad, 2000.0 / 6378137.0, 1e-12);
  EXPECT_DOUBLE_EQ(g.altitude_m, 30.0);  // altitude = h0 - down exactly
  // At 60 deg the east scale shrinks by cos(lat): 1 deg of longitude = pi/180 (R_N + h) cos lat.
  const double lat = std::numbers::pi / 3;
  const double rn = 6378137.0 / std::sqrt(1.0 - 0.00669437999014 * std::sin(lat) * std::sin(lat));
  const Geodetic g2 =
      geodetic_from_ned({lat, 0.1, 10.0}, {0.0, std::numbers::pi / 180 * (rn + 10.0) * std::cos(lat), 0.0});
  EXPECT_NEAR(g2.longitude_rad, 0.1 + std::numbers::pi / 180, 1e-12);
}

TEST(VisualGeodesy, NedToEcefRotation) {
  // At lat 0, lon 0: north -> +z, east -> +y, down -> -x.
  const auto q = quat_ecef_from_ned(0.0, 0.0);
  const auto n = quat_rotate(q, {1, 0, 0});
  const auto e = quat_rotate(q, {0, 1, 0});
  const auto d = quat_rotate(q, {0, 0, 1});
  EXPECT_NEAR(n[2], 1.0, 1e-15);
  EXPECT_NEAR(e[1], 1.0, 1e-15);
  EXPECT_NEAR(d[0], -1.0, 1e-15);
  // Anywhere: down is minus the ellipsoid normal (cos lat cos lon, cos lat sin lon, sin lat).
  const double lat = 0.7, lon = -1.2;
  const auto d2 = quat_rotate(quat_ecef_from_ned(lat, lon), {0, 0, 1});
  EXPECT_NEAR(d2[0], -std::cos(lat) * std::cos(lon), 1e-15);
  EXPECT_NEAR(d2[1], -std::cos(lat) * std::sin(lon), 1e-15);
  EXPECT_NEAR(d2[2], -std::sin(lat), 1e-15);
}

TEST(VisualGeodesy, MultiplayerOrientationPointsTheBowAlongTheHeading) {
  // The FlightGear ship message carries q_ecef_ship as angle-axis. Rebuilt
  // from it, the ship's x axis must be the local north vector for heading 0
  // (-sin lat cos lon, -sin lat sin lon, cos lat) and local east for 90 deg.
  const double lat = 0.8725, lon = -0.0871;
  for (double yaw : {0.0, std::numbers::pi / 2}) {
    const std::array<double, 4> q_ws{std::cos(yaw / 2), 0.0, 0.0, std::sin(yaw / 2)};
    const auto aa = quat_angle_axis(quat_multiply(quat_ecef_from_ned(lat, lon), q_ws));
    const double angle = std::sqrt(aa[0] * aa[0] + aa[1] * aa[1] + aa[2] * aa[2]);
    const std::array<double, 4> q{std::cos(angle / 2), std::sin(angle / 2) * aa[0] / angle,
                                  std::sin(angle / 2) * aa[1] / angle, std::sin(angle / 2) * aa[2] / angle};
    const auto bow = quat_rotate(q, {1.0, 0.0, 0.0});
    const std::array<double, 3> north{-std::sin(lat) * std::cos(lon), -std::sin(lat) * std::sin(lon), std::cos(lat)};
    const std::array<double, 3> east{-std::sin(lon), std::cos(lon), 0.0};
    const auto& want = yaw == 0.0 ? north : east;
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(bow[i], want[i], 1e-12) << "yaw " << yaw << " axis " << i;
  }
}

TEST(VisualGeodesy, AngleAxisAndEuler) {
  // 90 deg about z: angle-axis (0, 0, pi/2); Euler yaw pi/2.
  const std::array<double, 4> q{std::cos(std::numbers::pi / 4), 0.0, 0.0, std::sin(std::numbers::pi / 4)};
  const auto aa = quat_angle_axis(q);
  EXPECT_NEAR(aa[2], std::numbers::pi / 2, 1e-15);
  const auto neg = quat_angle_axis({-q[0], -q[1], -q[2], -q[3]});  // same rotation
  EXPECT_NEAR(neg[2], std::numbers::pi / 2, 1e-15);
  const auto eu = euler_from_quat(q);
  EXPECT_NEAR(eu[2], std::numbers::pi / 2, 1e-15);
  EXPECT_NEAR(eu[0], 0.0, 1e-15);
}

TEST(VisualGeodesy, CompleteFrameFillsDerivedFields) {
  VisualFrame f;
  f.heli.position_ned_m = {0.0, 0.0, -20.0};
  f.heli.velocity_ned_mps = {0.0, 0.0, 1.0};  // descending 1 m/s
  f.ship.spot_position_ned_m = {-30.0, 40.0, -8.0};
  f.sim_time_s = 12.5;
  complete_visual_frame(f, {0.5, 0.1, 0.0, 1782028800.0});
  EXPECT_DOUBLE_EQ(f.utc_s, 1782028812.5);  // place.utc + sim time
  EXPECT_DOUBLE_EQ(f.heli.latitude_rad, 0.5);
  EXPECT_DOUBLE_EQ(f.heli.altitude_m, 20.0);
  EXPECT_DOUBLE_EQ(f.hud.vertical_speed_mps, -1.0);
  EXPECT_DOUBLE_EQ(f.hud.distance_to_spot_m, 50.0);                        // 3-4-5 triangle
  EXPECT_NEAR(f.hud.bearing_to_spot_rad, std::atan2(40.0, -30.0), 1e-15);  // south-east, about 126.87 deg
}

}  // namespace
