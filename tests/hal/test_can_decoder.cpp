// CANaerospace, generic signals, error frames and candump lines.
#include <gtest/gtest.h>

#include <linux/can/error.h>

#include <cmath>
#include <limits>

#include "hal/inceptors/can_decoder.hpp"

namespace hsim::hal {
namespace {

DeviceSpec cas_device(int node = -1) {
  DeviceSpec d;
  d.kind = DeviceKind::kCan;
  d.protocol = CanProtocol::kCanAerospace;
  d.match.can_node = node;
  d.period_ms = 10.0;
  add_default_bindings(d);
  return d;
}

TEST(CanAerospace, FloatFrameLayout) {
  // CANaerospace v1.7: byte 0 node, 1 data type (2 = FLOAT), 2 service code,
  // 3 message code, 4..7 IEEE float big-endian. 0.5f = 0x3F000000.
  const CanFrame f = make_canaerospace_float(401, 7, 42, 0.5f);
  EXPECT_EQ(f.len, 8);
  EXPECT_EQ(f.data[0], 7);
  EXPECT_EQ(f.data[1], 2);
  EXPECT_EQ(f.data[3], 42);
  EXPECT_EQ(f.data[4], 0x3F);
  EXPECT_EQ(f.data[5], 0x00);
  CasMessage m;
  ASSERT_EQ(decode_canaerospace(f, m), DecodeResult::kOk);
  EXPECT_EQ(m.id, 401U);
  EXPECT_EQ(m.node, 7);
  EXPECT_EQ(m.message_code, 42);
  EXPECT_DOUBLE_EQ(m.value, 0.5);
}

TEST(CanAerospace, Short2IsScaledBy32767) {
  CasMessage m;
  ASSERT_EQ(decode_canaerospace(make_canaerospace_short2(400, 1, 0, -32767, 0), m), DecodeResult::kOk);
  EXPECT_DOUBLE_EQ(m.value, -1.0);
  ASSERT_EQ(decode_canaerospace(make_canaerospace_short2(400, 1, 0, 16384, 0), m), DecodeResult::kOk);
  EXPECT_NEAR(m.value, 16384.0 / 32767.0, 1e-12);
}

TEST(CanAerospace, RejectsBadFrames) {
  CasMessage m;
  CanFrame f = make_canaerospace_float(400, 1, 0, 0.1f);
  f.len = 7;
  EXPECT_EQ(decode_canaerospace(f, m), DecodeResult::kWrongLength);
  f = make_canaerospace_float(400, 1, 0, 0.1f);
  f.data[1] = 3;  // LONG
  EXPECT_EQ(decode_canaerospace(f, m), DecodeResult::kWrongType);
  EXPECT_EQ(decode_canaerospace(make_canaerospace_float(400, 1, 0, std::numeric_limits<float>::quiet_NaN()), m),
            DecodeResult::kNonFinite);
  EXPECT_EQ(decode_canaerospace(make_canaerospace_float(400, 1, 0, std::numeric_limits<float>::infinity()), m),
            DecodeResult::kNonFinite);
  EXPECT_EQ(decode_canaerospace(make_canaerospace_float(400, 1, 0, 1.5f), m), DecodeResult::kOutOfRange);
  f = make_canaerospace_float(400, 1, 0, 0.1f);
  f.rtr = true;
  EXPECT_EQ(decode_canaerospace(f, m), DecodeResult::kWrongType);
}

TEST(CanDeviceDecoder, DefaultBindingsSignsAndRanges) {
  CanDeviceDecoder dec(cas_device());
  SourceOutput out;
  SourceCounters c;
  dec.handle(make_canaerospace_float(400, 1, 0, 0.25f), out, c);  // pitch, aft positive
  dec.handle(make_canaerospace_float(401, 1, 0, -0.5f), out, c);  // roll
  dec.handle(make_canaerospace_float(403, 1, 0, 0.75f), out, c);  // yaw, right positive
  dec.handle(make_canaerospace_float(404, 1, 0, 0.0f), out, c);   // collective, up positive
  EXPECT_FLOAT_EQ(out.axes[0].value, -0.25f);                     // cyclic_x forward-positive: aft 0.25 -> -0.25
  EXPECT_FLOAT_EQ(out.axes[1].value, -0.5f);
  EXPECT_FLOAT_EQ(out.axes[3].value, 0.75f);
  EXPECT_FLOAT_EQ(out.axes[2].value, 0.5f);  // collective -1..+1 -> 0..1: 0 -> 0.5
  EXPECT_DOUBLE_EQ(out.axes[0].raw, 0.25);   // the uncalibrated value, for `hsim calibrate`
  EXPECT_EQ(c.accepted, 4U);
  EXPECT_EQ(c.rejected(), 0U);
}

TEST(CanDeviceDecoder, MessageCodeGapsAndRepeats) {
  CanDeviceDecoder dec(cas_device());
  SourceOutput out;
  SourceCounters c;
  rt::Nanos t = 1'000'000;
  auto send = [&](std::uint8_t code) {
    CanFrame f = make_canaerospace_float(401, 1, code, 0.1f);
    f.t_kernel_ns = (t += 10'000'000);
    dec.handle(f, out, c);
  };
  send(250);
  send(251);
  send(254);  // 252 and 253 lost
  send(254);  // repeated
  send(2);    // wraps: 255, 0, 1 lost
  send(1);    // older
  EXPECT_EQ(c.sequence_gaps, 5U);
  EXPECT_EQ(c.rejected_sequence, 2U);
  EXPECT_EQ(c.accepted, 4U);
}

TEST(CanDeviceDecoder, ForeignNodeRejected) {
  CanDeviceDecoder dec(cas_device(12));
  SourceOutput out;
  SourceCounters c;
  dec.handle(make_canaerospace_float(401, 13, 0, 0.1f), out, c);
  EXPECT_EQ(c.rejected_peer, 1U);
  EXPECT_FALSE(out.axes[1].fresh);
  dec.handle(make_canaerospace_float(401, 12, 1, 0.1f), out, c);
  EXPECT_TRUE(out.axes[1].fresh);
}

TEST(CanDeviceDecoder, FloodIsRateLimited) {
  // 10 ms period -> limit max(1000, 4/0.01) = 1000 frames/s per id, burst 50.
  CanDeviceDecoder dec(cas_device());
  SourceOutput out;
  SourceCounters c;
  // 10000 frames in 100 ms (100 kHz): at most burst + 100 ms * 1000/s are accepted.
  for (int i = 0; i < 10000; ++i) {
    CanFrame f = make_canaerospace_float(401, 1, static_cast<std::uint8_t>(i), 0.1f);
    f.t_kernel_ns = 1'000'000'000 + i * 10'000;
    dec.handle(f, out, c);
  }
  EXPECT_LE(c.accepted, 50U + 101U);
  EXPECT_GE(c.accepted, 100U);
  EXPECT_EQ(c.accepted + c.rejected_flood, 10000U);
}

TEST(CanSignal, LittleAndBigEndianSignedUnsigned) {
  CanSignal s;
  s.can_id = 0x181;
  s.byte_offset = 2;
  s.width_bits = 16;
  s.is_signed = true;
  s.scale = 1.0 / 32767.0;
  CanFrame f;
  f.id = 0x181;
  f.len = 8;
  f.data[2] = 0x01;  // 0x8001 LE = -32767
  f.data[3] = 0x80;
  double v = 0.0;
  ASSERT_EQ(decode_signal(s, f, v), DecodeResult::kOk);
  EXPECT_DOUBLE_EQ(v, -1.0);
  s.big_endian = true;  // 0x0180 = 384
  ASSERT_EQ(decode_signal(s, f, v), DecodeResult::kOk);
  EXPECT_DOUBLE_EQ(v, 384.0 / 32767.0);
  s.is_signed = false;
  s.big_endian = false;
  s.scale = 1.0;
  ASSERT_EQ(decode_signal(s, f, v), DecodeResult::kOk);
  EXPECT_DOUBLE_EQ(v, 32769.0);
  // 12-bit field in bits 4..15 of a little-endian word (a CANopen 12-bit ADC value)
  CanSignal s12;
  s12.byte_offset = 0;
  s12.bit_offset = 4;
  s12.width_bits = 12;
  CanFrame g;
  g.len = 2;
  encode_signal_raw(s12, 0xABC, g);
  EXPECT_EQ(g.data[0], 0xC0);
  EXPECT_EQ(g.data[1], 0xAB);
  ASSERT_EQ(decode_signal(s12, g, v), DecodeResult::kOk);
  EXPECT_DOUBLE_EQ(v, 0xABC);
  // one-bit button at bit 3 of byte 5
  CanSignal b;
  b.byte_offset = 5;
  b.bit_offset = 3;
  b.width_bits = 1;
  CanFrame h;
  h.len = 6;
  h.data[5] = 0x08;
  ASSERT_EQ(decode_signal(b, h, v), DecodeResult::kOk);
  EXPECT_DOUBLE_EQ(v, 1.0);
}

TEST(CanSignal, RejectsShortFramesNonFiniteAndRange) {
  CanSignal s;
  s.byte_offset = 6;
  s.width_bits = 32;
  s.is_float = true;
  CanFrame f;
  f.len = 8;
  double v = 0.0;
  EXPECT_EQ(decode_signal(s, f, v), DecodeResult::kWrongLength);
  s.byte_offset = 4;
  encode_signal_raw(s, 0x7FC00000, f);  // NaN
  EXPECT_EQ(decode_signal(s, f, v), DecodeResult::kNonFinite);
  CanSignal u;
  u.width_bits = 8;
  u.valid_max = 100.0;
  CanFrame g;
  g.len = 1;
  g.data[0] = 200;
  EXPECT_EQ(decode_signal(u, g, v), DecodeResult::kOutOfRange);
}

TEST(CanBusMonitor, PassiveBusOffRestart) {
  CanBusMonitor m;
  SourceCounters c;
  CanFrame e;
  e.error = true;
  e.len = 8;
  e.id = CAN_ERR_CRTL;
  e.data[1] = CAN_ERR_CRTL_TX_WARNING;
  e.data[6] = 97;
  EXPECT_TRUE(m.on_error_frame(e, c));
  EXPECT_EQ(m.state(), CanBusState::kWarning);
  EXPECT_EQ(m.tx_errors(), 97);
  e.data[1] = CAN_ERR_CRTL_TX_PASSIVE;
  e.data[6] = 128;
  m.on_error_frame(e, c);
  EXPECT_EQ(m.state(), CanBusState::kPassive);
  e.id = CAN_ERR_BUSOFF;
  m.on_error_frame(e, c);
  EXPECT_EQ(m.state(), CanBusState::kBusOff);
  EXPECT_EQ(m.status_bits(), static_cast<std::uint32_t>(kStatusBusOff));
  e.id = CAN_ERR_RESTARTED;
  m.on_error_frame(e, c);
  EXPECT_EQ(m.state(), CanBusState::kActive);
  EXPECT_EQ(c.bus_warning, 1U);
  EXPECT_EQ(c.bus_passive, 1U);
  EXPECT_EQ(c.bus_off, 1U);
  EXPECT_EQ(c.bus_restarts, 1U);
  EXPECT_EQ(c.error_frames, 4U);
}

TEST(Candump, ParsesCanUtilsLogLines) {
  CanFrame f;
  std::string iface;
  ASSERT_TRUE(parse_candump_line("(1436509052.249713) vcan0 044#2A366C2BBA", f, &iface));
  EXPECT_EQ(iface, "vcan0");
  EXPECT_EQ(f.t_kernel_ns, 1436509052249713000LL);
  EXPECT_EQ(f.id, 0x44U);
  EXPECT_FALSE(f.extended);
  EXPECT_EQ(f.len, 5);
  EXPECT_EQ(f.data[4], 0xBA);
  ASSERT_TRUE(parse_candump_line("(0.000001) can1 12345678#", f));
  EXPECT_TRUE(f.extended);
  EXPECT_EQ(f.id, 0x12345678U);
  EXPECT_EQ(f.len, 0);
  ASSERT_TRUE(parse_candump_line("(1.5) can0 123#R", f));
  EXPECT_TRUE(f.rtr);
  ASSERT_TRUE(parse_candump_line("(1.000000) can0 123##1" + std::string(24, 'A'), f));
  EXPECT_TRUE(f.fd);
  EXPECT_EQ(f.fd_flags, 1);
  EXPECT_EQ(f.len, 12);
  ASSERT_TRUE(parse_candump_line("(1.000000) can0 20000040#0000000000000000", f));
  EXPECT_TRUE(f.error);
  EXPECT_EQ(f.id, static_cast<std::uint32_t>(CAN_ERR_BUSOFF));
  ASSERT_TRUE(parse_candump_line("(1.000000) can0 190#0102 R", f));  // trailing direction flag
  EXPECT_EQ(f.len, 2);
}

TEST(Candump, RejectsMalformedLines) {
  CanFrame f;
  for (const char* bad : {"", "vcan0 123#00", "(1.0) vcan0 1234#00", "(1.0) vcan0 123#0", "(1.0) vcan0 123#GG",
                          "(1.0) vcan0 123#000000000000000000", "(1.0) vcan0 800#00", "(x.0) vcan0 123#00",
                          "(1.0) vcan0 123##1"
                          "000000000000000000"}) {
    EXPECT_FALSE(parse_candump_line(bad, f)) << bad;
  }
}

TEST(Candump, FormatRoundTrips) {
  for (const char* line :
       {"(1436509052.249713) vcan0 044#2A366C2BBA", "(12.000100) can0 1ABCDEF0#00FF", "(3.000000) can0 123#R",
        "(3.000000) can0 123#R4", "(3.000000) can0 123##10011223344556677"}) {
    CanFrame f;
    std::string iface;
    ASSERT_TRUE(parse_candump_line(line, f, &iface)) << line;
    EXPECT_EQ(format_candump_line(f, iface), line);
  }
}

}  // namespace
}  // namespace hsim::hal
