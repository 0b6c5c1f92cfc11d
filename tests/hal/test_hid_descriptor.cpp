#include <gtest/gtest.h>

#include <string>

#include "hal/inceptors/hidraw_descriptor.hpp"
#include "hal/inceptors/hidraw_source.hpp"
#include "hid_test_descriptors.hpp"

namespace hsim::hal {
namespace {

using testdata::kGripDescriptor;

TEST(HidDescriptor, ParsesTheGrip) {
  HidReportDescriptor d;
  std::string err;
  ASSERT_TRUE(parse_hid_descriptor(kGripDescriptor, sizeof kGripDescriptor, d, err)) << err;
  EXPECT_TRUE(d.uses_report_ids);
  EXPECT_EQ(d.report_bytes(1), testdata::kGripReportBytes);
  EXPECT_EQ(d.button_count(), 128U);
  const int x = d.find_usage(0x01, 0x30);
  const int rz = d.find_usage(0x01, 0x35);
  const int thr = d.find_usage(0x02, 0xBB);
  ASSERT_GE(x, 0);
  ASSERT_GE(rz, 0);
  ASSERT_GE(thr, 0);
  EXPECT_EQ(d.fields[static_cast<std::size_t>(x)].bit_offset, 0U);
  EXPECT_EQ(d.fields[static_cast<std::size_t>(x)].logical_max, 65535);
  EXPECT_EQ(d.fields[static_cast<std::size_t>(rz)].bit_offset, 32U);
  EXPECT_EQ(d.fields[static_cast<std::size_t>(rz)].logical_min, -1024);
  EXPECT_EQ(d.fields[static_cast<std::size_t>(thr)].bit_offset, 48U);
  EXPECT_EQ(d.fields[static_cast<std::size_t>(thr)].bit_size, 12U);
}

TEST(HidDescriptor, DecodesAxesAndMoreThan80Buttons) {
  HidReportDescriptor d;
  std::string err;
  ASSERT_TRUE(parse_hid_descriptor(kGripDescriptor, sizeof kGripDescriptor, d, err)) << err;
  bool buttons[128] = {};
  buttons[0] = true;
  buttons[99] = true;   // button 100
  buttons[127] = true;  // button 128
  std::uint8_t r[testdata::kGripReportBytes];
  testdata::make_grip_report(r, 40000, 100, -1000, 4095, buttons);
  std::int32_t v = 0;
  ASSERT_TRUE(hid_field_value(d, d.fields[static_cast<std::size_t>(d.find_usage(1, 0x30))], 0, r, sizeof r, v));
  EXPECT_EQ(v, 40000);
  ASSERT_TRUE(hid_field_value(d, d.fields[static_cast<std::size_t>(d.find_usage(1, 0x35))], 0, r, sizeof r, v));
  EXPECT_EQ(v, -1000);
  ASSERT_TRUE(hid_field_value(d, d.fields[static_cast<std::size_t>(d.find_usage(2, 0xBB))], 0, r, sizeof r, v));
  EXPECT_EQ(v, 4095);
  for (std::uint32_t n : {1U, 2U, 100U, 127U, 128U}) {
    bool pressed = false;
    const HidButtonRef b = hid_find_button(d, n);
    ASSERT_GE(b.field, 0) << n;
    ASSERT_TRUE(hid_button_pressed(d, b, r, sizeof r, pressed));
    EXPECT_EQ(pressed, n == 1 || n == 100 || n == 128) << n;
  }
  EXPECT_LT(hid_find_button(d, 129).field, 0);
}

TEST(HidDescriptor, ArrayButtons) {
  HidReportDescriptor d;
  std::string err;
  ASSERT_TRUE(parse_hid_descriptor(testdata::kArrayButtonsDescriptor, sizeof testdata::kArrayButtonsDescriptor, d, err))
      << err;
  EXPECT_FALSE(d.uses_report_ids);
  EXPECT_EQ(d.report_bytes(0), 4U);
  EXPECT_EQ(d.button_count(), 200U);
  const std::uint8_t r[4] = {5, 150, 0, 0};
  for (std::uint32_t n : {5U, 150U, 6U, 200U}) {
    bool pressed = false;
    ASSERT_TRUE(hid_button_pressed(d, hid_find_button(d, n), r, sizeof r, pressed));
    EXPECT_EQ(pressed, n == 5 || n == 150) << n;
  }
}

TEST(HidDescriptor, RejectsMalformed) {
  HidReportDescriptor d;
  std::string err;
  const std::uint8_t truncated[] = {0x05, 0x01, 0x27, 0xFF};
  EXPECT_FALSE(parse_hid_descriptor(truncated, sizeof truncated, d, err));
  const std::uint8_t unbalanced[] = {0xA1, 0x01, 0x75, 0x08, 0x95, 0x01, 0x09, 0x30, 0x81, 0x02};
  EXPECT_FALSE(parse_hid_descriptor(unbalanced, sizeof unbalanced, d, err));
  const std::uint8_t no_size[] = {0xA1, 0x01, 0x95, 0x01, 0x81, 0x02, 0xC0};
  EXPECT_FALSE(parse_hid_descriptor(no_size, sizeof no_size, d, err));
  const std::uint8_t pop[] = {0xB4};
  EXPECT_FALSE(parse_hid_descriptor(pop, sizeof pop, d, err));
  const std::uint8_t huge[] = {0x75, 0x20, 0x97, 0xFF, 0xFF, 0xFF, 0x00, 0x81, 0x02};  // 32 x 16M bits
  EXPECT_FALSE(parse_hid_descriptor(huge, sizeof huge, d, err));
  const std::uint8_t reversed[] = {0x05, 0x09, 0x19, 0x10, 0x29, 0x01};
  EXPECT_FALSE(parse_hid_descriptor(reversed, sizeof reversed, d, err));
}

DeviceSpec grip_spec() {
  DeviceSpec s;
  s.kind = DeviceKind::kHidraw;
  AxisBinding x;
  x.axis = Axis::kCyclicX;
  x.input = (0x01u << 16) | 0x31;  // Y: forward = pushing the stick = lower Y on most sticks
  x.input_name = "Y";
  x.cal.invert = true;
  s.axes.push_back(x);
  AxisBinding c;
  c.axis = Axis::kCollective;
  c.cal.centred = false;
  c.input = (0x02u << 16) | 0xBB;
  c.input_name = "Throttle";
  s.axes.push_back(c);
  ButtonBinding b;
  b.button = Button::kAfcsDisengage;
  b.input = 100;
  b.input_name = "100";
  s.buttons.push_back(b);
  return s;
}

TEST(HidReportMapper, MapsBindingsAndRejectsBadReports) {
  HidReportDescriptor d;
  std::string err;
  ASSERT_TRUE(parse_hid_descriptor(kGripDescriptor, sizeof kGripDescriptor, d, err));
  HidReportMapper m;
  ASSERT_TRUE(m.bind(grip_spec(), d, err)) << err;
  bool buttons[128] = {};
  buttons[99] = true;
  std::uint8_t r[testdata::kGripReportBytes];
  testdata::make_grip_report(r, 0, 0, 0, 4095, buttons);
  SourceOutput out;
  SourceCounters c;
  m.handle(r, sizeof r, 1000, out, c);
  EXPECT_EQ(c.accepted, 1U);
  EXPECT_FLOAT_EQ(out.axes[0].value, 1.0f);  // Y = 0 (full forward, inverted) -> +1
  EXPECT_FLOAT_EQ(out.axes[2].value, 1.0f);  // throttle 4095 of 0..4095
  EXPECT_TRUE((out.buttons & button_bit(Button::kAfcsDisengage)) != 0);
  SourceOutput o2;
  m.handle(r, sizeof r - 1, 2000, o2, c);
  EXPECT_EQ(c.rejected_length, 1U);
  r[0] = 2;
  m.handle(r, sizeof r, 3000, o2, c);
  EXPECT_EQ(c.rejected_type, 1U);
  EXPECT_FALSE(o2.axes[0].fresh);
  // Binding a usage the device lacks is an error that names it.
  DeviceSpec bad = grip_spec();
  bad.axes[0].input = (0x01u << 16) | 0x36;
  bad.axes[0].input_name = "Slider";
  EXPECT_FALSE(m.bind(bad, d, err));
  EXPECT_NE(err.find("Slider"), std::string::npos);
}

TEST(HidReportMapper, ConfiguredLayoutFallback) {
  DeviceSpec s;
  s.kind = DeviceKind::kHidraw;
  s.hid_use_layout = true;
  s.hid_report_bytes = 3;
  s.hid_layout.push_back({0, 0, 12, false, 0, 4095});  // field 0: 12-bit axis
  s.hid_layout.push_back({0, 23, 1, false, 0, 1});     // field 1: a button in the last bit
  AxisBinding a;
  a.axis = Axis::kPedals;
  a.input = 0;
  a.input_name = "0";
  s.axes.push_back(a);
  ButtonBinding b;
  b.button = Button::kPedalTrimRelease;
  b.input = 1;
  b.input_name = "1";
  s.buttons.push_back(b);
  HidReportMapper m;
  std::string err;
  ASSERT_TRUE(m.bind_layout(s, err)) << err;
  const std::uint8_t r[3] = {0xFF, 0x0F, 0x80};
  SourceOutput out;
  SourceCounters c;
  m.handle(r, 3, 1, out, c);
  EXPECT_FLOAT_EQ(out.axes[3].value, 1.0f);
  EXPECT_TRUE((out.buttons & button_bit(Button::kPedalTrimRelease)) != 0);
  m.handle(r, 2, 1, out, c);
  EXPECT_EQ(c.rejected_length, 1U);
}

}  // namespace
}  // namespace hsim::hal
