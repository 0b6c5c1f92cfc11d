// Scripted inputs and replays in virtual time: same ticks, same samples.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <sstream>
#include <vector>

#include "hal/inceptors/inceptor_hub.hpp"
#include "hal/inceptors/inceptor_scripted.hpp"

namespace hsim::hal {
namespace {

constexpr rt::Nanos kMs = 1'000'000;
constexpr rt::Nanos kTick = 2'600'000;  // the dynamics step

TEST(Script, ParsesAndInterpolates) {
  std::istringstream in(
      "# t  cx   cy  coll  ped  buttons  shape\n"
      "0     0    0   0.5   0\n"
      "1.0   0.5  -   -     -   trim_release  ramp\n"
      "2.0   -    -   0.7   -1  -             step\n");
  DeviceSpec spec;
  spec.kind = DeviceKind::kScripted;
  ScriptedSource s(spec, parse_script(in, "t.script"));
  std::array<double, kAxisCount> a{};
  std::uint64_t b = 0;
  s.evaluate(0.5, a, b);
  EXPECT_DOUBLE_EQ(a[0], 0.25);  // halfway up the ramp
  EXPECT_DOUBLE_EQ(a[2], 0.5);
  EXPECT_EQ(b, 0U);
  s.evaluate(1.5, a, b);
  EXPECT_DOUBLE_EQ(a[0], 0.5);
  EXPECT_EQ(b, button_bit(Button::kTrimRelease));
  s.evaluate(2.0, a, b);
  EXPECT_DOUBLE_EQ(a[2], 0.7);
  EXPECT_DOUBLE_EQ(a[3], -1.0);
  std::istringstream bad("0 2.0 0 0 0\n");
  EXPECT_THROW(parse_script(bad, "bad.script"), std::runtime_error);
  std::istringstream bad2("0 0 0 0 0 no_such_button\n");
  EXPECT_THROW(parse_script(bad2, "bad2.script"), std::runtime_error);
}

std::string candump_log() {
  std::ostringstream log;
  // 100 Hz CANaerospace roll and pedal frames for 0.5 s, then silence.
  for (int i = 0; i < 50; ++i) {
    CanFrame roll = make_canaerospace_float(401, 1, static_cast<std::uint8_t>(i), 0.02f * static_cast<float>(i) - 0.5f);
    roll.t_kernel_ns = 1'700'000'000LL * rt::kNanosPerSecond + i * 10 * kMs;
    log << format_candump_line(roll, "can0") << "\n";
    CanFrame yaw = make_canaerospace_float(403, 1, static_cast<std::uint8_t>(i), 0.25f);
    yaw.t_kernel_ns = roll.t_kernel_ns + 1 * kMs;
    log << format_candump_line(yaw, "can0") << "\n";
  }
  return log.str();
}

std::vector<InceptorSample> run_replay(const std::string& text) {
  RigSpec rig;
  DeviceSpec d;
  d.name = "can-replay";
  d.kind = DeviceKind::kReplayCandump;
  d.interface = "";
  d.period_ms = 10.0;
  add_default_bindings(d);
  rig.devices.push_back(d);
  std::istringstream in(text);
  CandumpReplaySource src(d, in, "mem.log");
  InceptorHub hub(rig);
  hub.set_connected(0, true, 0);
  std::vector<InceptorSample> out;
  for (int k = 0; k < 400; ++k) {  // 1.04 s of dynamics steps
    const rt::Nanos now = k * kTick;
    SourceOutput o;
    src.poll(o, now);
    hub.merge(0, o, now);
    hub.update(now);
    out.push_back(hub.sample());
  }
  return out;
}

TEST(CandumpReplay, PlaysInVirtualTimeAndRepeatsBitIdentically) {
  const std::string log = candump_log();
  const auto a = run_replay(log);
  const auto b = run_replay(log);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(InceptorSample)), 0);
  // At step 100 (260 ms) the frame of 260 ms (i = 26) has played: roll = 0.02 * 26 - 0.5.
  EXPECT_NEAR(a[100].axis(Axis::kCyclicY).value, 0.02 * 26 - 0.5, 1e-6);
  EXPECT_FLOAT_EQ(a[100].axis(Axis::kPedals).value, 0.25f);
  EXPECT_EQ(a[100].axis(Axis::kPedals).state, ChannelState::kValid);
  EXPECT_EQ(a[100].axis(Axis::kCyclicX).state, ChannelState::kWaiting);  // never sent
  // The last frame is at 490 ms (+1 ms for yaw); stale after 30 ms more, failed after 500 ms.
  EXPECT_EQ(a[200].axis(Axis::kCyclicY).state, ChannelState::kValid);   // 520 ms: exactly 30 ms old
  EXPECT_EQ(a[201].axis(Axis::kCyclicY).state, ChannelState::kStale);   // 522.6 ms
  EXPECT_EQ(a[399].axis(Axis::kCyclicY).state, ChannelState::kFailed);  // 1037 ms
}

TEST(EvdevReplay, PlaysRecordedStream) {
  const std::string rec =
      "N: test stick\nI: 0003 1234 5678 0001\nA: 00 0 1000 0 0 0\n"
      "E: 10.000000 0003 0000 1000\nE: 10.000000 0000 0000 0000\n"
      "E: 10.100000 0003 0000 0\nE: 10.100000 0000 0000 0000\n";
  DeviceSpec d;
  d.kind = DeviceKind::kReplayEvdev;
  AxisBinding x;
  x.axis = Axis::kCyclicY;
  x.input = 0;
  d.axes.push_back(x);
  std::istringstream in(rec);
  EvdevReplaySource src(d, in, "mem.evemu");
  SourceOutput o;
  src.poll(o, 5 * kMs);  // first poll anchors the recording
  EXPECT_FLOAT_EQ(o.axes[1].value, 1.0f);
  EXPECT_EQ(o.axes[1].t_kernel_ns, 5 * kMs);
  SourceOutput o2;
  src.poll(o2, 104 * kMs);
  EXPECT_FALSE(o2.axes[1].fresh);
  src.poll(o2, 105 * kMs);
  EXPECT_FLOAT_EQ(o2.axes[1].value, -1.0f);
  EXPECT_TRUE(src.finished());
}

}  // namespace
}  // namespace hsim::hal
