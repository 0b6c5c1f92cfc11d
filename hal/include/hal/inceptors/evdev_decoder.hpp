#pragma once
// evdev event streams -> channel values, shared by the live evdev backend
// and the replay of recorded streams (evemu-record text format, so a stream
// recorded with evemu-record or with `hsim` plays back the same way).
#include <array>
#include <cstdint>
#include <iosfwd>
#include <string>
#include <string_view>
#include <vector>

#include "hal/inceptors/inceptor_rig.hpp"
#include "hal/inceptors/inceptor_source.hpp"
#include "hal/inceptors/rig_names.hpp"
#include "rt/time.hpp"

namespace hsim::hal {

struct EvdevEvent {
  rt::Nanos t_ns = 0;  // event time (CLOCK_MONOTONIC after EVIOCSCLOCKID; recording time in replays)
  std::uint16_t type = 0;
  std::uint16_t code = 0;
  std::int32_t value = 0;
};

class EvdevDecoder {
 public:
  explicit EvdevDecoder(const DeviceSpec& spec);
  // The device's range for an absolute axis (input_absinfo min/max). Bindings
  // without a configured calibration take it.
  void set_abs_range(std::uint16_t code, std::int32_t min, std::int32_t max) noexcept;
  // Current state of an axis / key (after open or a resync), applied as one packet.
  void seed_abs(std::uint16_t code, std::int32_t value, rt::Nanos t) noexcept;
  void seed_key(std::uint16_t code, bool pressed, rt::Nanos t) noexcept;
  // One event. Values are buffered until SYN_REPORT, which applies the packet
  // with its time; after SYN_DROPPED everything up to the next SYN_REPORT is
  // dropped (the caller resynchronises the state).
  void handle(const EvdevEvent& e, SourceOutput& out, SourceCounters& c) noexcept;
  // libevdev reported SYN_DROPPED and will hand over the state deltas (which
  // end with their own SYN_REPORT): forget the half packet, count it.
  void begin_resync(SourceOutput& out, SourceCounters& c) noexcept;
  // Applies what seed_*() buffered, as one packet at time t.
  void commit(rt::Nanos t, SourceOutput& out, SourceCounters& c) noexcept { flush(t, out, c); }
  const std::vector<AxisBinding>& axes() const noexcept { return axes_; }
  const std::vector<ButtonBinding>& buttons() const noexcept { return buttons_; }

 private:
  void flush(rt::Nanos t, SourceOutput& out, SourceCounters& c) noexcept;
  std::vector<AxisBinding> axes_;
  std::vector<ButtonBinding> buttons_;
  std::array<std::int8_t, kAbsCount> abs_binding_{};
  std::array<std::int16_t, kKeyCount> key_binding_{};  // first binding; duplicates searched
  std::array<std::int32_t, kAbsCount> abs_min_{};
  std::array<std::int32_t, kAbsCount> abs_max_{};
  std::array<bool, kAbsCount> abs_known_{};
  std::vector<std::int32_t> pending_axis_;  // per axis binding
  std::vector<bool> pending_axis_set_;
  std::vector<std::int8_t> pending_button_;  // -1 = unchanged
  bool any_pending_ = false;
  bool dropping_ = false;
};

// A recorded evdev stream (evemu-record text).
struct EvdevRecording {
  std::string name;
  std::uint16_t bustype = 0, vendor = 0, product = 0, version = 0;
  struct Abs {
    std::uint16_t code;
    std::int32_t min, max, fuzz, flat, resolution;
  };
  std::vector<Abs> abs;
  std::vector<EvdevEvent> events;
};

// "E: 12.345678 0003 0000 32768" -> event. Returns false for anything else.
bool parse_evemu_event_line(std::string_view line, EvdevEvent& out) noexcept;
// Whole file; throws std::runtime_error("file:line: what") on a malformed line.
EvdevRecording parse_evemu(std::istream& in, const std::string& file_name);
void write_evemu(std::ostream& out, const EvdevRecording& rec);

}  // namespace hsim::hal
