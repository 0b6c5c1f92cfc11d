#pragma once
// The narrow interface every inceptor backend implements, and what one poll
// of a backend hands to the hub.
#include <array>
#include <cstdint>
#include <string>

#include "hal/inceptors/inceptor_rig.hpp"
#include "hal/inceptors/inceptor_sample.hpp"
#include "rt/time.hpp"

namespace hsim::hal {

// Counters of one source. Written only by the thread that polls it.
struct SourceCounters {
  std::uint64_t frames = 0;           // frames / reports / datagrams / event packets seen
  std::uint64_t accepted = 0;         // that changed at least one channel
  std::uint64_t rejected_length = 0;  // wrong length / DLC / truncated
  std::uint64_t rejected_type = 0;    // wrong data type, version, magic, report id
  std::uint64_t rejected_range = 0;   // value outside its valid range
  std::uint64_t rejected_nonfinite = 0;
  std::uint64_t rejected_flood = 0;     // over the per-identifier rate limit
  std::uint64_t rejected_peer = 0;      // datagram from a peer not configured / foreign CAN node
  std::uint64_t rejected_sequence = 0;  // duplicate or older sequence / message code
  std::uint64_t sequence_gaps = 0;      // frames missing according to sequence / message codes
  std::uint64_t unmapped = 0;           // valid frames nothing is bound to
  std::uint64_t resyncs = 0;            // evdev SYN_DROPPED
  std::uint64_t disconnects = 0;
  std::uint64_t reconnects = 0;
  std::uint64_t error_frames = 0;  // CAN error frames
  std::uint64_t bus_warning = 0;   // transitions into error-warning
  std::uint64_t bus_passive = 0;   // transitions into error-passive
  std::uint64_t bus_off = 0;
  std::uint64_t bus_restarts = 0;
  std::uint64_t read_errors = 0;
  std::uint64_t kernel_drops = 0;  // frames the kernel dropped (socket queue full, SO_RXQ_OVFL)
  std::uint64_t no_timestamp = 0;  // frames without a kernel timestamp (read time used)

  std::uint64_t rejected() const noexcept {
    return rejected_length + rejected_type + rejected_range + rejected_nonfinite + rejected_flood + rejected_peer +
           rejected_sequence;
  }
};

// What a poll produced: the newest value of every axis it touched and the
// state of the buttons it provides. Fixed size, no allocation.
struct SourceOutput {
  struct AxisValue {
    bool fresh = false;
    float value = 0.0f;
    rt::Nanos t_kernel_ns = 0;
    double raw = 0.0;  // the device's value before calibration (for `hsim calibrate`)
  };
  std::array<AxisValue, kAxisCount> axes{};
  std::uint64_t buttons_mask = 0;  // buttons this source drives
  std::uint64_t buttons = 0;       // their state
  bool buttons_fresh = false;
  rt::Nanos t_buttons_kernel_ns = 0;
  rt::Nanos t_read_ns = 0;
  std::uint32_t flags = 0;  // StatusBits the source raises (bus state, resync, replay)

  void clear() noexcept { *this = SourceOutput{}; }
  void set_axis(Axis a, double v, rt::Nanos t_kernel, double raw = 0.0) noexcept {
    AxisValue& x = axes[static_cast<std::size_t>(a)];
    x.fresh = true;
    x.value = static_cast<float>(v);
    x.t_kernel_ns = t_kernel;
    x.raw = raw;
  }
  void set_button(Button b, bool pressed, rt::Nanos t_kernel) noexcept {
    const std::uint64_t bit = button_bit(b);
    buttons_mask |= bit;
    buttons = pressed ? (buttons | bit) : (buttons & ~bit);
    buttons_fresh = true;
    t_buttons_kernel_ns = t_kernel;
  }
};

enum class PollStatus : std::uint8_t {
  kOk = 0,        // read what was there (possibly nothing)
  kDisconnected,  // the device went away; the hub will call reopen() later
  kError,         // a read error that did not lose the device (counted)
};

class InceptorSource {
 public:
  virtual ~InceptorSource() = default;
  InceptorSource() = default;
  InceptorSource(const InceptorSource&) = delete;
  InceptorSource& operator=(const InceptorSource&) = delete;

  // File descriptor to wait on (EPOLLIN), or -1 for a source that runs on
  // time alone (scripted, replay) or is currently closed.
  virtual int fd() const noexcept = 0;
  // Reads everything available without blocking. `now` is the time of the
  // poll on the clock in use (CLOCK_MONOTONIC, or virtual time for replays).
  virtual PollStatus poll(SourceOutput& out, rt::Nanos now) noexcept = 0;
  // Looks for the device again (by its identity) after a disconnect. Returns
  // true when it is open again. May allocate; never called from an RT task.
  virtual bool reopen() { return false; }
  // For time-driven sources: the next instant at which poll() has something
  // new (so the I/O thread can sleep until then); -1 = none / fd-driven.
  virtual rt::Nanos next_event_ns() const noexcept { return -1; }
  virtual bool connected() const noexcept { return fd() >= 0; }
  // One line about the device found (identity, node, range).
  virtual std::string describe() const = 0;

  const SourceCounters& counters() const noexcept { return counters_; }

 protected:
  SourceCounters counters_{};
};

}  // namespace hsim::hal
