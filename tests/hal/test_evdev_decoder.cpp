#include <gtest/gtest.h>

#include <sstream>

#include "hal/inceptors/evdev_decoder.hpp"

namespace hsim::hal {
namespace {

constexpr std::uint16_t kAbsX = 0x00, kAbsRz = 0x05, kBtnTrigger = 0x120;

DeviceSpec stick() {
  DeviceSpec s;
  s.kind = DeviceKind::kEvdev;
  AxisBinding x;
  x.axis = Axis::kCyclicY;
  x.input = kAbsX;
  s.axes.push_back(x);
  AxisBinding p;
  p.axis = Axis::kPedals;
  p.input = kAbsRz;
  s.axes.push_back(p);
  ButtonBinding b;
  b.button = Button::kTrimRelease;
  b.input = kBtnTrigger;
  s.buttons.push_back(b);
  return s;
}

TEST(EvdevDecoder, AppliesPacketsAtSynReport) {
  EvdevDecoder d(stick());
  d.set_abs_range(kAbsX, 0, 1023);
  d.set_abs_range(kAbsRz, -512, 511);
  SourceOutput out;
  SourceCounters c;
  d.handle({100, kEvAbs, kAbsX, 1023}, out, c);
  d.handle({100, kEvKey, kBtnTrigger, 1}, out, c);
  EXPECT_FALSE(out.axes[1].fresh);  // not before SYN_REPORT
  d.handle({100, kEvSyn, kSynReport, 0}, out, c);
  EXPECT_TRUE(out.axes[1].fresh);
  EXPECT_FLOAT_EQ(out.axes[1].value, 1.0f);
  EXPECT_EQ(out.axes[1].t_kernel_ns, 100);
  EXPECT_TRUE((out.buttons & button_bit(Button::kTrimRelease)) != 0);
  // centre of -512..511 is -0.5: the decoder maps min/centre/max piecewise
  d.handle({200, kEvAbs, kAbsRz, -512}, out, c);
  d.handle({200, kEvSyn, kSynReport, 0}, out, c);
  EXPECT_FLOAT_EQ(out.axes[3].value, -1.0f);
}

TEST(EvdevDecoder, SynDroppedDiscardsUntilNextReport) {
  EvdevDecoder d(stick());
  d.set_abs_range(kAbsX, 0, 1000);
  SourceOutput out;
  SourceCounters c;
  d.handle({1, kEvAbs, kAbsX, 100}, out, c);
  d.handle({1, kEvSyn, kSynDropped, 0}, out, c);
  d.handle({2, kEvAbs, kAbsX, 900}, out, c);
  d.handle({2, kEvSyn, kSynReport, 0}, out, c);
  EXPECT_FALSE(out.axes[1].fresh);
  EXPECT_EQ(c.resyncs, 1U);
  EXPECT_TRUE((out.flags & kStatusResynced) != 0);
  d.handle({3, kEvAbs, kAbsX, 1000}, out, c);
  d.handle({3, kEvSyn, kSynReport, 0}, out, c);
  EXPECT_FLOAT_EQ(out.axes[1].value, 1.0f);
}

TEST(EvdevDecoder, OutOfRangeRejected) {
  EvdevDecoder d(stick());
  d.set_abs_range(kAbsX, 0, 1000);
  SourceOutput out;
  SourceCounters c;
  d.handle({1, kEvAbs, kAbsX, 1001}, out, c);
  d.handle({1, kEvKey, kBtnTrigger, 7}, out, c);
  d.handle({1, kEvSyn, kSynReport, 0}, out, c);
  EXPECT_EQ(c.rejected_range, 2U);
  EXPECT_FALSE(out.axes[1].fresh);
}

TEST(Evemu, ParsesAndWritesRecordings) {
  const std::string text =
      "# EVEMU 1.3\n"
      "N: Thrustmaster T.16000M\n"
      "I: 0003 044f b10a 0111\n"
      "A: 00 0 16383 0 63 0\n"
      "E: 0.000000 0003 0000 8192\t# EV_ABS / ABS_X 8192\n"
      "E: 0.000000 0000 0000 0000\t# ------------ SYN_REPORT (0) ----------\n"
      "E: 0.010000 0001 0120 1\n"
      "E: 0.010000 0000 0000 0000\n";
  std::istringstream in(text);
  const EvdevRecording r = parse_evemu(in, "rec.evemu");
  EXPECT_EQ(r.name, "Thrustmaster T.16000M");
  EXPECT_EQ(r.vendor, 0x044f);
  EXPECT_EQ(r.product, 0xb10a);
  ASSERT_EQ(r.abs.size(), 1U);
  EXPECT_EQ(r.abs[0].max, 16383);
  EXPECT_EQ(r.abs[0].flat, 63);
  ASSERT_EQ(r.events.size(), 4U);
  EXPECT_EQ(r.events[2].t_ns, 10'000'000);
  EXPECT_EQ(r.events[2].code, 0x120);
  std::ostringstream out;
  write_evemu(out, r);
  std::istringstream back(out.str());
  const EvdevRecording r2 = parse_evemu(back, "rec2.evemu");
  ASSERT_EQ(r2.events.size(), r.events.size());
  for (std::size_t i = 0; i < r.events.size(); ++i) {
    EXPECT_EQ(r2.events[i].t_ns, r.events[i].t_ns);
    EXPECT_EQ(r2.events[i].value, r.events[i].value);
  }
  std::istringstream bad("E: 1.0 0003 zz 1\n");
  EXPECT_THROW(parse_evemu(bad, "bad.evemu"), std::runtime_error);
  std::istringstream backwards("E: 1.0 0003 0000 1\nE: 0.5 0003 0000 1\n");
  EXPECT_THROW(parse_evemu(backwards, "b.evemu"), std::runtime_error);
}

}  // namespace
}  // namespace hsim::hal
