#include "hal/inceptors/inceptor_hub.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace hsim::hal {

namespace {
constexpr std::size_t kButtonsChannel = kAxisCount;
std::string channel_label(std::size_t ch) {
  return ch < kAxisCount ? std::string(axis_name(static_cast<Axis>(ch))) : std::string("buttons");
}
}  // namespace

std::string describe_event(const InceptorEvent& e, const RigSpec& rig) {
  const std::string dev = e.device < rig.devices.size() ? rig.devices[e.device].name : std::string("-");
  const double t = static_cast<double>(e.t_ns) * 1e-9;
  switch (e.kind) {
    case InceptorEventKind::kChannelStale:
      return fmt::format("{:.3f} s: {} stale (last value held, caution) [{}]", t, channel_label(e.channel), dev);
    case InceptorEventKind::kChannelFailed:
      return fmt::format("{:.3f} s: {} FAILED (no input for {:.0f} ms) [{}]", t, channel_label(e.channel),
                         rig.failed_after_ms, dev);
    case InceptorEventKind::kChannelRecovered:
      return fmt::format("{:.3f} s: {} valid again [{}]", t, channel_label(e.channel), dev);
    case InceptorEventKind::kFailSafeEngaged:
      return fmt::format("{:.3f} s: fail-safe {} engaged", t, failsafe_name(static_cast<FailSafe>(e.value)));
    case InceptorEventKind::kFailSafeCleared: return fmt::format("{:.3f} s: fail-safe cleared", t);
    case InceptorEventKind::kDeviceLost: return fmt::format("{:.3f} s: device {} lost", t, dev);
    case InceptorEventKind::kDeviceFound: return fmt::format("{:.3f} s: device {} found", t, dev);
    case InceptorEventKind::kBusStateChanged:
      return fmt::format("{:.3f} s: device {} bus status 0x{:x}", t, dev, e.value);
  }
  return "?";
}

InceptorHub::InceptorHub(const RigSpec& rig) : rig_(rig) {
  n_devices_ = rig_.devices.size();
  if (n_devices_ > kMaxDevices) throw std::invalid_argument(fmt::format("at most {} devices in a rig", kMaxDevices));
  const auto failed_ns = static_cast<rt::Nanos>(std::llround(rig_.failed_after_ms * 1e6));
  for (auto& c : ch_) {
    c.event_driven = true;
    c.failed_ns = failed_ns;
    c.stale_ns = static_cast<rt::Nanos>(std::llround(rig_.stale_max_ms * 1e6));
  }
  for (std::size_t d = 0; d < n_devices_; ++d) {
    const DeviceSpec& dev = rig_.devices[d];
    event_driven_[d] = dev.period_ms <= 0.0;
    for (const AxisBinding& b : dev.axes) {
      Channel& c = ch_[static_cast<std::size_t>(b.axis)];
      const double period = b.period_ms > 0.0 ? b.period_ms : dev.period_ms;
      const bool driven = period <= 0.0;
      if (!driven)
        c.stale_ns = c.mapped && !c.event_driven ? std::min(c.stale_ns, stale_after_ns(rig_, period))
                                                 : stale_after_ns(rig_, period);
      c.event_driven = c.event_driven && driven;
      c.mapped = true;
      c.providers |= 1u << d;
    }
    if (!dev.buttons.empty()) {
      Channel& c = ch_[kButtonsChannel];
      if (dev.period_ms > 0.0) c.stale_ns = stale_after_ns(rig_, dev.period_ms);
      c.event_driven = c.event_driven && dev.period_ms <= 0.0;
      c.mapped = true;
      c.providers |= 1u << d;
    }
  }
  for (std::size_t a = 0; a < kAxisCount; ++a) {
    sample_.axes[a].state = ch_[a].mapped ? ChannelState::kWaiting : ChannelState::kNoSource;
  }
  sample_.buttons_state = ch_[kButtonsChannel].mapped ? ChannelState::kWaiting : ChannelState::kNoSource;
}

void InceptorHub::emit(rt::Nanos t, InceptorEventKind k, std::size_t device, std::size_t channel,
                       std::uint8_t value) noexcept {
  InceptorEvent e;
  e.t_ns = t;
  e.kind = k;
  e.device = static_cast<std::uint8_t>(std::min<std::size_t>(device, 0xff));
  e.channel = static_cast<std::uint8_t>(std::min<std::size_t>(channel, 0xff));
  e.value = value;
  if (!events_.push(e)) ++counters_.events_dropped;
}

void InceptorHub::merge(std::size_t device, const SourceOutput& out, rt::Nanos now) noexcept {
  if (device >= n_devices_) return;
  rt::Nanos newest = sample_.t_kernel_ns;
  bool any = false;
  for (std::size_t a = 0; a < kAxisCount; ++a) {
    const SourceOutput::AxisValue& v = out.axes[a];
    if (!v.fresh || !ch_[a].mapped) continue;
    AxisChannel& s = sample_.axes[a];
    s.value = v.value;
    s.t_kernel_ns = v.t_kernel_ns;
    s.device = static_cast<std::uint8_t>(device);
    ++s.updates;
    ch_[a].t_alive_ns =
        std::max(ch_[a].t_alive_ns, std::max(v.t_kernel_ns, event_driven_[device] ? now : v.t_kernel_ns));
    ch_[a].device = static_cast<std::uint8_t>(device);
    if (s.state != ChannelState::kValid) {
      if (s.state == ChannelState::kStale || s.state == ChannelState::kFailed) {
        emit(now, InceptorEventKind::kChannelRecovered, device, a, static_cast<std::uint8_t>(ChannelState::kValid));
      }
      s.state = ChannelState::kValid;
    }
    newest = std::max(newest, v.t_kernel_ns);
    any = true;
  }
  if (out.buttons_fresh && ch_[kButtonsChannel].mapped) {
    // Only the buttons in the mask changed (evdev reports a key when it changes).
    dev_buttons_[device] = (dev_buttons_[device] & ~out.buttons_mask) | (out.buttons & out.buttons_mask);
    dev_button_mask_[device] |= out.buttons_mask;
    std::uint64_t b = 0;
    for (std::size_t d = 0; d < n_devices_; ++d) b |= dev_buttons_[d];
    sample_.buttons = b;
    Channel& c = ch_[kButtonsChannel];
    c.t_alive_ns = std::max(c.t_alive_ns, event_driven_[device] ? now : out.t_buttons_kernel_ns);
    if (sample_.buttons_state != ChannelState::kValid) {
      if (sample_.buttons_state == ChannelState::kStale || sample_.buttons_state == ChannelState::kFailed) {
        emit(now, InceptorEventKind::kChannelRecovered, device, kButtonsChannel,
             static_cast<std::uint8_t>(ChannelState::kValid));
      }
      sample_.buttons_state = ChannelState::kValid;
    }
    newest = std::max(newest, out.t_buttons_kernel_ns);
    any = true;
  }
  if (out.flags != dev_flags_[device]) {
    const std::uint32_t bus = kStatusBusWarning | kStatusBusOff;
    if ((out.flags & bus) != (dev_flags_[device] & bus)) {
      emit(now, InceptorEventKind::kBusStateChanged, device, 0xff, static_cast<std::uint8_t>(out.flags & bus));
    }
    dev_flags_[device] = out.flags & (bus | kStatusReplay);  // resync/rejecting flags are one-shot
  }
  sample_.status |= out.flags & (kStatusResynced | kStatusRejecting);
  if (any) {
    sample_.t_kernel_ns = newest;
    sample_.t_read_ns = out.t_read_ns != 0 ? out.t_read_ns : now;
  }
}

void InceptorHub::set_connected(std::size_t device, bool connected, rt::Nanos now) noexcept {
  if (device >= n_devices_ || connected_[device] == connected) return;
  connected_[device] = connected;
  if (connected) {
    ++counters_.devices_found;
    emit(now, InceptorEventKind::kDeviceFound, device, 0xff, 0);
    // An event-driven device is alive from the moment it is open.
    for (auto& c : ch_) {
      if ((c.providers & (1u << device)) != 0 && event_driven_[device]) c.t_alive_ns = std::max(c.t_alive_ns, now);
    }
  } else {
    ++counters_.devices_lost;
    emit(now, InceptorEventKind::kDeviceLost, device, 0xff, 0);
    // An event-driven device was alive until now: its channels go stale at
    // once (held) and fail 500 ms from here.
    for (auto& c : ch_) {
      if ((c.providers & (1u << device)) != 0 && event_driven_[device]) c.t_alive_ns = std::max(c.t_alive_ns, now);
    }
  }
}

bool InceptorHub::judge(std::size_t ch, rt::Nanos now, ChannelState& state) noexcept {
  const Channel& c = ch_[ch];
  if (!c.mapped || state == ChannelState::kWaiting || state == ChannelState::kNoSource) return false;
  // An event-driven channel stays alive while one of its devices is open.
  bool present = false;
  bool any_event_driven_present = false;
  for (std::size_t d = 0; d < n_devices_; ++d) {
    if ((c.providers & (1u << d)) == 0) continue;
    if (connected_[d]) {
      present = true;
      if (event_driven_[d]) any_event_driven_present = true;
    }
  }
  rt::Nanos alive = c.t_alive_ns;
  if (any_event_driven_present) alive = now;
  const rt::Nanos age = now - alive;
  ChannelState next = ChannelState::kValid;
  if (age > c.failed_ns) {
    next = ChannelState::kFailed;
  } else if (age > c.stale_ns || !present) {
    next = ChannelState::kStale;
  }
  if (next == state) return false;
  // Recovery to valid happens only through a fresh input (merge), never by time.
  if (next == ChannelState::kValid) return false;
  if (next == ChannelState::kStale && state == ChannelState::kFailed) return false;
  state = next;
  const std::uint8_t dev = c.device;
  if (next == ChannelState::kStale) {
    ++counters_.stale[ch];
    emit(now, InceptorEventKind::kChannelStale, dev, ch, static_cast<std::uint8_t>(next));
  } else {
    ++counters_.failed[ch];
    emit(now, InceptorEventKind::kChannelFailed, dev, ch, static_cast<std::uint8_t>(next));
  }
  return true;
}

bool InceptorHub::update(rt::Nanos now) noexcept {
  bool changed = false;
  for (std::size_t a = 0; a < kAxisCount; ++a) changed |= judge(a, now, sample_.axes[a].state);
  changed |= judge(kButtonsChannel, now, sample_.buttons_state);
  std::uint32_t status = sample_.status & (kStatusResynced | kStatusRejecting);
  bool failed = false;
  for (std::size_t a = 0; a < kAxisCount; ++a) {
    if (sample_.axes[a].state == ChannelState::kStale) status |= kStatusCaution;
    if (sample_.axes[a].state == ChannelState::kFailed) {
      status |= kStatusFailed;
      failed = true;
    }
  }
  if (sample_.buttons_state == ChannelState::kStale) status |= kStatusCaution;
  if (sample_.buttons_state == ChannelState::kFailed) status |= kStatusFailed;
  for (std::size_t d = 0; d < n_devices_; ++d) {
    if (!connected_[d] && rig_.devices[d].required) status |= kStatusDeviceLost;
    status |= dev_flags_[d];
  }
  sample_.status = status;
  const FailSafe fs = failed ? rig_.failsafe : FailSafe::kNone;
  if (fs != sample_.failsafe) {
    if (fs != FailSafe::kNone) {
      ++counters_.failsafe_engaged;
      emit(now, InceptorEventKind::kFailSafeEngaged, 0xff, 0xff, static_cast<std::uint8_t>(fs));
    } else {
      emit(now, InceptorEventKind::kFailSafeCleared, 0xff, 0xff, 0);
    }
    sample_.failsafe = fs;
    changed = true;
  }
  return changed;
}

rt::Nanos InceptorHub::next_deadline_ns() const noexcept {
  rt::Nanos next = INT64_MAX;
  auto consider = [&](std::size_t ch, ChannelState s) {
    const Channel& c = ch_[ch];
    if (!c.mapped) return;
    if (s == ChannelState::kValid) next = std::min(next, c.t_alive_ns + c.stale_ns + 1);
    if (s == ChannelState::kValid || s == ChannelState::kStale) next = std::min(next, c.t_alive_ns + c.failed_ns + 1);
  };
  for (std::size_t a = 0; a < kAxisCount; ++a) consider(a, sample_.axes[a].state);
  consider(kButtonsChannel, sample_.buttons_state);
  return next;
}

}  // namespace hsim::hal
