#include <gtest/gtest.h>

#include <cstring>
#include <limits>

#include "hal/inceptors/udp_inceptor_datagram.hpp"

namespace hsim::hal {
namespace {

UdpInceptorDatagram example() {
  UdpInceptorDatagram d;
  d.sequence = 0x01020304;
  d.valid_mask = 0xF | kUdpValidButtons;
  d.send_time_ns = 123456789012345LL;
  d.axes = {0.25f, -0.5f, 0.75f, 1.0f};
  d.buttons = button_bit(Button::kTrimRelease) | button_bit(Button::kAfcsDisengage);
  d.period_us = 4000;
  return d;
}

TEST(UdpDatagram, LayoutIsLittleEndianAndFixed) {
  std::uint8_t buf[kUdpInceptorBytes];
  encode_udp_inceptor(example(), buf);
  EXPECT_EQ(std::memcmp(buf, "HSIN", 4), 0);
  EXPECT_EQ(buf[4], 1);  // version 1, LE
  EXPECT_EQ(buf[5], 0);
  EXPECT_EQ(buf[6], 56);
  EXPECT_EQ(buf[8], 0x04);  // sequence LE
  EXPECT_EQ(buf[11], 0x01);
  EXPECT_EQ(buf[13], 0x01);  // valid mask bit 8 (buttons)
  // 0.25f = 0x3E800000 at offset 24, little-endian
  EXPECT_EQ(buf[24], 0x00);
  EXPECT_EQ(buf[27], 0x3E);
  EXPECT_EQ(buf[40], 0x41);  // buttons: bits 0 and 6
  EXPECT_EQ(buf[48], 0xA0);  // 4000 = 0x0FA0
  EXPECT_EQ(buf[49], 0x0F);
  UdpInceptorDatagram d;
  ASSERT_EQ(decode_udp_inceptor(buf, sizeof buf, d), DecodeResult::kOk);
  EXPECT_EQ(d.sequence, 0x01020304U);
  EXPECT_EQ(d.send_time_ns, 123456789012345LL);
  EXPECT_FLOAT_EQ(d.axes[1], -0.5f);
  EXPECT_EQ(d.buttons, example().buttons);
  EXPECT_EQ(d.period_us, 4000U);
}

TEST(UdpDatagram, RejectsWhatMustNotReachTheModel) {
  std::uint8_t buf[kUdpInceptorBytes];
  UdpInceptorDatagram d;
  encode_udp_inceptor(example(), buf);
  EXPECT_EQ(decode_udp_inceptor(buf, 55, d), DecodeResult::kWrongLength);
  EXPECT_EQ(decode_udp_inceptor(nullptr, 56, d), DecodeResult::kWrongLength);
  buf[0] = 'X';
  EXPECT_EQ(decode_udp_inceptor(buf, sizeof buf, d), DecodeResult::kWrongType);
  encode_udp_inceptor(example(), buf);
  buf[4] = 2;  // version 2
  EXPECT_EQ(decode_udp_inceptor(buf, sizeof buf, d), DecodeResult::kWrongType);
  encode_udp_inceptor(example(), buf);
  buf[52] = 1;  // reserved
  EXPECT_EQ(decode_udp_inceptor(buf, sizeof buf, d), DecodeResult::kWrongType);
  UdpInceptorDatagram bad = example();
  bad.axes[0] = std::numeric_limits<float>::quiet_NaN();
  encode_udp_inceptor(bad, buf);
  EXPECT_EQ(decode_udp_inceptor(buf, sizeof buf, d), DecodeResult::kNonFinite);
  bad = example();
  bad.axes[2] = -0.2f;  // collective below 0
  encode_udp_inceptor(bad, buf);
  EXPECT_EQ(decode_udp_inceptor(buf, sizeof buf, d), DecodeResult::kOutOfRange);
  bad.valid_mask = 0xB | kUdpValidButtons;  // collective not valid: its value is not looked at
  encode_udp_inceptor(bad, buf);
  EXPECT_EQ(decode_udp_inceptor(buf, sizeof buf, d), DecodeResult::kOk);
  EXPECT_FLOAT_EQ(d.axes[2], 0.0f);
  bad = example();
  bad.buttons = std::uint64_t{1} << 40;  // no such button
  encode_udp_inceptor(bad, buf);
  EXPECT_EQ(decode_udp_inceptor(buf, sizeof buf, d), DecodeResult::kOutOfRange);
}

}  // namespace
}  // namespace hsim::hal
