// Staleness, failure and fail-safe on the virtual clock.
#include <gtest/gtest.h>

#include "hal/inceptors/inceptor_hub.hpp"
#include "rt/alloc_counter.hpp"

namespace hsim::hal {
namespace {

constexpr rt::Nanos kMs = 1'000'000;

RigSpec rig_with(double can_period_ms, bool with_evdev) {
  RigSpec r;
  DeviceSpec can;
  can.name = "pedals";
  can.kind = DeviceKind::kCan;
  can.period_ms = can_period_ms;
  add_default_bindings(can);  // all four axes
  r.devices.push_back(can);
  if (with_evdev) {
    DeviceSpec ev;
    ev.name = "grip";
    ev.kind = DeviceKind::kEvdev;
    ev.period_ms = 0.0;
    ButtonBinding b;
    b.button = Button::kTrimRelease;
    b.input = 0x120;
    ev.buttons.push_back(b);
    r.devices.push_back(ev);
  }
  return r;
}

SourceOutput axis_out(Axis a, double v, rt::Nanos t) {
  SourceOutput o;
  o.set_axis(a, v, t);
  o.t_read_ns = t;
  return o;
}

TEST(Hub, StaleAfterThreePeriodsFailedAfter500ms) {
  // 10 ms period: stale after 3 x 10 = 30 ms; failed after 500 ms.
  InceptorHub hub(rig_with(10.0, false));
  hub.set_connected(0, true, 0);
  EXPECT_EQ(hub.sample().axis(Axis::kPedals).state, ChannelState::kWaiting);
  EXPECT_EQ(hub.sample().axis(Axis::kPedals).state, ChannelState::kWaiting);
  const rt::Nanos t0 = 1000 * kMs;
  for (std::size_t a = 0; a < kAxisCount; ++a) hub.merge(0, axis_out(static_cast<Axis>(a), 0.3, t0), t0);
  hub.update(t0);
  EXPECT_EQ(hub.sample().axis(Axis::kPedals).state, ChannelState::kValid);
  hub.update(t0 + 30 * kMs);
  EXPECT_EQ(hub.sample().axis(Axis::kPedals).state, ChannelState::kValid);
  hub.update(t0 + 31 * kMs);
  EXPECT_EQ(hub.sample().axis(Axis::kPedals).state, ChannelState::kStale);
  EXPECT_FLOAT_EQ(hub.sample().axis(Axis::kPedals).value, 0.3f);  // held
  EXPECT_TRUE((hub.sample().status & kStatusCaution) != 0);
  EXPECT_EQ(hub.sample().failsafe, FailSafe::kNone);
  hub.update(t0 + 500 * kMs);
  EXPECT_EQ(hub.sample().axis(Axis::kPedals).state, ChannelState::kStale);
  hub.update(t0 + 501 * kMs);
  EXPECT_EQ(hub.sample().axis(Axis::kPedals).state, ChannelState::kFailed);
  EXPECT_EQ(hub.sample().failsafe, FailSafe::kHoldAttitude);
  EXPECT_TRUE((hub.sample().status & kStatusFailed) != 0);
  EXPECT_EQ(hub.counters().stale[static_cast<std::size_t>(Axis::kPedals)], 1U);
  EXPECT_EQ(hub.counters().failed[static_cast<std::size_t>(Axis::kPedals)], 1U);
  EXPECT_EQ(hub.counters().failsafe_engaged, 1U);
  // Events in order for the log: 4 x stale, 4 x failed, fail-safe.
  InceptorEvent e;
  int stale = 0, failed = 0, fs = 0;
  while (hub.events().pop(e)) {
    stale += e.kind == InceptorEventKind::kChannelStale;
    failed += e.kind == InceptorEventKind::kChannelFailed;
    fs += e.kind == InceptorEventKind::kFailSafeEngaged;
    EXPECT_FALSE(describe_event(e, hub.rig()).empty());
  }
  EXPECT_EQ(stale, 4);
  EXPECT_EQ(failed, 4);
  EXPECT_EQ(fs, 1);
  // Recovery needs fresh input for every failed axis.
  const rt::Nanos t1 = t0 + 600 * kMs;
  hub.merge(0, axis_out(Axis::kPedals, -0.2, t1), t1);
  hub.update(t1);
  EXPECT_EQ(hub.sample().axis(Axis::kPedals).state, ChannelState::kValid);
  EXPECT_EQ(hub.sample().failsafe, FailSafe::kHoldAttitude);  // the other three are still failed
  for (Axis a : {Axis::kCyclicX, Axis::kCyclicY, Axis::kCollective}) hub.merge(0, axis_out(a, 0.0, t1), t1);
  hub.update(t1);
  EXPECT_EQ(hub.sample().failsafe, FailSafe::kNone);
}

TEST(Hub, StaleIsCappedAt50ms) {
  // 100 ms period: 3 periods = 300 ms, capped at 50 ms.
  InceptorHub hub(rig_with(100.0, false));
  hub.set_connected(0, true, 0);
  hub.merge(0, axis_out(Axis::kCyclicX, 0.1, 0), 0);
  hub.update(50 * kMs);
  EXPECT_EQ(hub.sample().axis(Axis::kCyclicX).state, ChannelState::kValid);
  hub.update(50 * kMs + 1);
  EXPECT_EQ(hub.sample().axis(Axis::kCyclicX).state, ChannelState::kStale);
  EXPECT_EQ(hub.next_deadline_ns(), 500 * kMs + 1);
}

TEST(Hub, FreezeFailSafe) {
  RigSpec r = rig_with(10.0, false);
  r.failsafe = FailSafe::kFreeze;
  InceptorHub hub(r);
  hub.set_connected(0, true, 0);
  hub.merge(0, axis_out(Axis::kCyclicX, 0.1, 0), 0);
  hub.update(501 * kMs);
  EXPECT_EQ(hub.sample().failsafe, FailSafe::kFreeze);
}

TEST(Hub, EventDrivenDeviceIsValidWhilePresentAndStaleWhenLost) {
  InceptorHub hub(rig_with(10.0, true));
  hub.set_connected(0, true, 0);
  hub.set_connected(1, true, 0);
  SourceOutput o;
  o.set_button(Button::kTrimRelease, true, 5 * kMs);
  hub.merge(1, o, 5 * kMs);
  hub.update(10'000 * kMs);  // ten seconds without a button event: still valid (sends on change)
  EXPECT_EQ(hub.sample().buttons_state, ChannelState::kValid);
  EXPECT_TRUE(hub.sample().pressed(Button::kTrimRelease));
  hub.set_connected(1, false, 10'001 * kMs);
  hub.update(10'001 * kMs);
  EXPECT_EQ(hub.sample().buttons_state, ChannelState::kStale);  // at once: the device is gone
  EXPECT_TRUE((hub.sample().status & kStatusDeviceLost) != 0);
  hub.update(10'502 * kMs);
  EXPECT_EQ(hub.sample().buttons_state, ChannelState::kFailed);
  // Replug: the mapping is the rig's, so the device's first packet restores it.
  hub.set_connected(1, true, 11'000 * kMs);
  SourceOutput o2;
  o2.set_button(Button::kTrimRelease, false, 11'000 * kMs);
  hub.merge(1, o2, 11'000 * kMs);
  hub.update(11'000 * kMs);
  EXPECT_EQ(hub.sample().buttons_state, ChannelState::kValid);
  EXPECT_FALSE(hub.sample().pressed(Button::kTrimRelease));
  EXPECT_EQ(hub.counters().devices_lost, 1U);
}

TEST(Hub, ButtonChangesMergeIntoTheDeviceState) {
  RigSpec r = rig_with(10.0, true);
  ButtonBinding b2;
  b2.button = Button::kAfcsEngage;
  b2.input = 0x121;
  r.devices[1].buttons.push_back(b2);
  InceptorHub hub(r);
  hub.set_connected(1, true, 0);
  SourceOutput a;
  a.set_button(Button::kTrimRelease, true, 1);
  hub.merge(1, a, 1);
  SourceOutput b;  // a later packet that only carries the other key
  b.set_button(Button::kAfcsEngage, true, 2);
  hub.merge(1, b, 2);
  EXPECT_TRUE(hub.sample().pressed(Button::kTrimRelease));
  EXPECT_TRUE(hub.sample().pressed(Button::kAfcsEngage));
  SourceOutput c;
  c.set_button(Button::kTrimRelease, false, 3);
  hub.merge(1, c, 3);
  EXPECT_FALSE(hub.sample().pressed(Button::kTrimRelease));
  EXPECT_TRUE(hub.sample().pressed(Button::kAfcsEngage));
}

TEST(Hub, UnmappedChannelsSayNoSource) {
  RigSpec r;
  DeviceSpec ev;
  ev.kind = DeviceKind::kEvdev;
  AxisBinding b;
  b.axis = Axis::kPedals;
  ev.axes.push_back(b);
  r.devices.push_back(ev);
  InceptorHub hub(r);
  EXPECT_EQ(hub.sample().axis(Axis::kCyclicX).state, ChannelState::kNoSource);
  EXPECT_EQ(hub.sample().axis(Axis::kPedals).state, ChannelState::kWaiting);
  EXPECT_EQ(hub.sample().buttons_state, ChannelState::kNoSource);
}

TEST(Hub, MergeAndUpdateDoNotAllocate) {
  InceptorHub hub(rig_with(10.0, true));
  hub.set_connected(0, true, 0);
  hub.set_connected(1, true, 0);
  rt::alloc_counter::Scope scope;
  for (int i = 0; i < 1000; ++i) {
    const rt::Nanos t = i * 3 * kMs;
    hub.merge(0, axis_out(Axis::kCyclicX, 0.001 * i, t), t);
    hub.update(t + (i % 50 == 0 ? 600 * kMs : 0));
    InceptorEvent e;
    while (hub.events().pop(e)) {
    }
  }
  EXPECT_EQ(scope.allocations(), 0U);
}

// The control loader's sample completes the rig's: the axes the rig has no
// device for, the union of the valid button sets, and its fail-safe only when
// it filled an axis.
TEST(FillMissing, LoaderCompletesTheRig) {
  InceptorSample rig;
  rig.seq = 10;
  rig.axis(Axis::kPedals) = AxisChannel{0.25f, ChannelState::kValid, 0, 0, 5, 100};
  rig.buttons = button_bit(Button::kAfcsDisengage);
  rig.buttons_state = ChannelState::kValid;
  rig.t_kernel_ns = 100;
  InceptorSample loader;
  loader.seq = 7;
  for (std::size_t a = 0; a < kAxisCount; ++a) loader.axes[a] = AxisChannel{0.5f, ChannelState::kStale, 0, 0, 3, 200};
  loader.buttons = button_bit(Button::kTrimRelease) | button_bit(Button::kBeepTrimFwd);
  loader.buttons_state = ChannelState::kValid;
  loader.failsafe = FailSafe::kHoldAttitude;
  loader.status = kStatusCaution;
  loader.t_kernel_ns = 200;
  InceptorSample m = rig;
  {
    rt::alloc_counter::Scope scope;
    fill_missing(m, loader, 3);
    EXPECT_EQ(scope.allocations(), 0U);
  }
  // The rig's pedals stay; the three other axes are the loader's, device 3.
  EXPECT_EQ(m.axis(Axis::kPedals).value, 0.25f);
  EXPECT_EQ(m.axis(Axis::kPedals).device, 0);
  for (const Axis a : {Axis::kCyclicX, Axis::kCyclicY, Axis::kCollective}) {
    EXPECT_EQ(m.axis(a).value, 0.5f);
    EXPECT_EQ(m.axis(a).state, ChannelState::kStale);
    EXPECT_EQ(m.axis(a).device, 3);
  }
  EXPECT_TRUE(m.pressed(Button::kAfcsDisengage));
  EXPECT_TRUE(m.pressed(Button::kTrimRelease));
  EXPECT_TRUE(m.pressed(Button::kBeepTrimFwd));
  EXPECT_EQ(m.buttons_state, ChannelState::kValid);
  EXPECT_EQ(m.failsafe, FailSafe::kHoldAttitude);
  EXPECT_EQ(m.status, static_cast<std::uint32_t>(kStatusCaution));
  EXPECT_EQ(m.t_kernel_ns, 200);
  EXPECT_EQ(m.seq, 17U);

  // A rig with every axis keeps them, and a failing loader's fail-safe does not apply.
  InceptorSample full = rig;
  for (std::size_t a = 0; a < kAxisCount; ++a) full.axes[a] = AxisChannel{-0.1f, ChannelState::kValid, 1, 0, 9, 50};
  fill_missing(full, loader, 3);
  for (std::size_t a = 0; a < kAxisCount; ++a) EXPECT_EQ(full.axes[a].device, 1);
  EXPECT_EQ(full.failsafe, FailSafe::kNone);
  // Buttons of a set that is not valid do not count; the better state wins.
  InceptorSample stale_buttons = loader;
  stale_buttons.buttons_state = ChannelState::kStale;
  InceptorSample none;
  fill_missing(none, stale_buttons, 3);
  EXPECT_EQ(none.buttons, 0U);
  EXPECT_EQ(none.buttons_state, ChannelState::kStale);
}

}  // namespace
}  // namespace hsim::hal
