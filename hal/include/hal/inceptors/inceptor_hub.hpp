#pragma once
// The hub merges what the sources read into one InceptorSample and judges
// each channel's health on the clock it is given (real or virtual):
//
//   valid   an input arrived (periodic inputs) or the device is present
//           (event-driven inputs, which send only on change: evdev, hidraw);
//   stale   no input for min(3 expected periods, 50 ms), or the device is
//           lost: the last valid value is held, a caution is raised;
//   failed  500 ms without input: the rig's fail-safe applies (hold +
//           AFCS attitude hold, or freeze).
// Every transition is an event (a ring for the non-RT logger) and a counter.
// No threads, no allocation after construction: it runs inside the I/O
// thread, or directly from a test or a replay on the virtual clock.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "hal/inceptors/inceptor_rig.hpp"
#include "hal/inceptors/inceptor_sample.hpp"
#include "hal/inceptors/inceptor_source.hpp"
#include "rt/ring.hpp"
#include "rt/time.hpp"

namespace hsim::hal {

enum class InceptorEventKind : std::uint8_t {
  kChannelStale,
  kChannelFailed,
  kChannelRecovered,
  kFailSafeEngaged,
  kFailSafeCleared,
  kDeviceLost,
  kDeviceFound,
  kBusStateChanged,
};

struct InceptorEvent {
  rt::Nanos t_ns = 0;
  InceptorEventKind kind = InceptorEventKind::kChannelStale;
  std::uint8_t device = 0xff;   // rig device index, 0xff = none
  std::uint8_t channel = 0xff;  // axis index, kAxisCount = buttons, 0xff = none
  std::uint8_t value = 0;       // new ChannelState, FailSafe or bus status bits
};
std::string describe_event(const InceptorEvent& e, const RigSpec& rig);

struct HubCounters {
  std::array<std::uint64_t, kAxisCount + 1> stale{};   // transitions into stale, per axis + buttons
  std::array<std::uint64_t, kAxisCount + 1> failed{};  // transitions into failed
  std::uint64_t failsafe_engaged = 0;
  std::uint64_t devices_lost = 0;
  std::uint64_t devices_found = 0;
  std::uint64_t events_dropped = 0;  // event ring full
};

class InceptorHub {
 public:
  static constexpr std::size_t kMaxDevices = hal::kMaxDevices;
  explicit InceptorHub(const RigSpec& rig);

  // Applies what device `device` read. `now` is the poll time.
  void merge(std::size_t device, const SourceOutput& out, rt::Nanos now) noexcept;
  void set_connected(std::size_t device, bool connected, rt::Nanos now) noexcept;
  // Re-judges every channel at `now`; returns true if a state changed.
  bool update(rt::Nanos now) noexcept;
  // The earliest instant at which a channel's state can change by time alone.
  rt::Nanos next_deadline_ns() const noexcept;
  void set_rejected_total(std::uint64_t n) noexcept { sample_.rejected_total = static_cast<std::uint32_t>(n); }

  const InceptorSample& sample() const noexcept { return sample_; }
  InceptorSample& mutable_sample() noexcept { return sample_; }
  const HubCounters& counters() const noexcept { return counters_; }
  rt::Ring<InceptorEvent, 256>& events() noexcept { return events_; }
  const RigSpec& rig() const noexcept { return rig_; }

 private:
  struct Channel {
    bool mapped = false;
    bool event_driven = false;  // all providers send on change only
    rt::Nanos stale_ns = 0;
    rt::Nanos failed_ns = 0;
    rt::Nanos t_alive_ns = 0;  // last instant the channel was known good
    std::uint8_t device = 0xff;
    std::uint32_t providers = 0;  // bit mask of rig devices that drive it
  };
  void emit(rt::Nanos t, InceptorEventKind k, std::size_t device, std::size_t channel, std::uint8_t value) noexcept;
  bool judge(std::size_t ch, rt::Nanos now, ChannelState& state) noexcept;

  RigSpec rig_;
  InceptorSample sample_{};
  std::array<Channel, kAxisCount + 1> ch_{};  // axes, then the buttons
  std::array<bool, kMaxDevices> connected_{};
  std::array<bool, kMaxDevices> event_driven_{};
  std::array<std::uint64_t, kMaxDevices> dev_buttons_{};
  std::array<std::uint64_t, kMaxDevices> dev_button_mask_{};
  std::array<std::uint32_t, kMaxDevices> dev_flags_{};
  std::size_t n_devices_ = 0;
  HubCounters counters_{};
  rt::Ring<InceptorEvent, 256> events_;
};

}  // namespace hsim::hal
