#pragma once
// CAN frame decoding shared by the SocketCAN backend and the candump replay:
// CANaerospace control messages, generic signals (CANopen PDOs, vendor
// frames), error frames (controller state) and can-utils log lines.
// Pure functions and small state machines: no sockets, no allocation per frame.
#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "hal/inceptors/inceptor_rig.hpp"
#include "hal/inceptors/inceptor_source.hpp"
#include "rt/time.hpp"

namespace hsim::hal {

struct CanFrame {
  std::uint32_t id = 0;  // 11 or 29 bit identifier, no flag bits
  bool extended = false;
  bool rtr = false;
  bool error = false;         // error frame (id holds the CAN_ERR_* class bits)
  bool fd = false;            // CAN FD frame (up to 64 bytes)
  std::uint8_t fd_flags = 0;  // CANFD_BRS 0x01, CANFD_ESI 0x02
  std::uint8_t len = 0;       // payload bytes (0..8 classic, 0..64 FD)
  std::array<std::uint8_t, 64> data{};
  rt::Nanos t_kernel_ns = 0;  // receive time on CLOCK_MONOTONIC (or the log's time for replays)
};

// ---- CANaerospace (Stock Flight Systems, "CANaerospace - Interface
// specification for airborne CAN applications", v1.7, 2006): 8-byte payload,
// byte 0 node id, 1 data type, 2 service code, 3 message code (+1 per
// transmission, wraps at 256), bytes 4..7 the datum, big-endian.
enum class CasType : std::uint8_t { kNoData = 0, kError = 1, kFloat = 2, kShort = 6, kShort2 = 12 };

struct CasMessage {
  std::uint32_t id = 0;
  std::uint8_t node = 0;
  std::uint8_t data_type = 0;
  std::uint8_t service_code = 0;
  std::uint8_t message_code = 0;
  double value = 0.0;  // FLOAT as is; SHORT / SHORT2 (first word) as int16 / 32767
};

enum class DecodeResult : std::uint8_t {
  kOk = 0,
  kWrongLength,
  kWrongType,
  kNonFinite,
  kOutOfRange,
};
const char* decode_result_name(DecodeResult r) noexcept;

// Decodes a control message whose value is normalised to -1..+1. Values
// outside [-1 - 1e-3, 1 + 1e-3] are out of range (a little margin for a
// sender's rounding); the returned value is clamped to [-1, 1].
DecodeResult decode_canaerospace(const CanFrame& f, CasMessage& out) noexcept;
// Builds a CANaerospace FLOAT frame (tests, the kernel lab, `hsim` tools).
CanFrame make_canaerospace_float(std::uint32_t id, std::uint8_t node, std::uint8_t message_code, float value) noexcept;
CanFrame make_canaerospace_short2(std::uint32_t id, std::uint8_t node, std::uint8_t message_code, std::int16_t a,
                                  std::int16_t b) noexcept;

// ---- generic signal: physical = raw * scale + offset, raw taken from
// ceil((bit_offset + width_bits) / 8) bytes at byte_offset, read as a
// little- or big-endian word, shifted right by bit_offset and masked.
DecodeResult decode_signal(const CanSignal& s, const CanFrame& f, double& physical) noexcept;
// Writes `raw` into a frame at the signal's place (tests, the kernel lab).
void encode_signal_raw(const CanSignal& s, std::uint64_t raw, CanFrame& f) noexcept;

// ---- error frames (linux/can/error.h)
enum class CanBusState : std::uint8_t { kActive = 0, kWarning, kPassive, kBusOff };
const char* can_bus_state_name(CanBusState s) noexcept;

class CanBusMonitor {
 public:
  // Updates the controller state from one error frame and counts the
  // transitions. Returns true if the state changed.
  bool on_error_frame(const CanFrame& f, SourceCounters& c) noexcept;
  CanBusState state() const noexcept { return state_; }
  std::uint8_t tx_errors() const noexcept { return tx_errors_; }
  std::uint8_t rx_errors() const noexcept { return rx_errors_; }
  std::uint32_t status_bits() const noexcept;

 private:
  CanBusState state_ = CanBusState::kActive;
  std::uint8_t tx_errors_ = 0;
  std::uint8_t rx_errors_ = 0;
};

// ---- can-utils log lines: "(1436509052.249713) vcan0 123#DEADBEEF",
// extended "12345678#..", RTR "123#R" / "123#R4", FD "123##<flags hex>DATA",
// error frames as extended ids with the 0x20000000 flag. Trailing fields
// (direction flags of newer can-utils) are ignored. Returns false for
// anything else; `iface` (optional) receives the interface name.
bool parse_candump_line(std::string_view line, CanFrame& out, std::string* iface = nullptr) noexcept;
std::string format_candump_line(const CanFrame& f, std::string_view iface);

// ---- the per-device decoder: node filter, message code tracking, rate
// limit, bindings. Used by the socket and the replay sources alike.
class CanDeviceDecoder {
 public:
  explicit CanDeviceDecoder(const DeviceSpec& spec);
  void handle(const CanFrame& f, SourceOutput& out, SourceCounters& c) noexcept;
  const CanBusMonitor& bus() const noexcept { return bus_; }
  // Identifiers the device listens to (for the socket's CAN_RAW_FILTER).
  std::vector<std::pair<std::uint32_t, bool>> identifiers() const;

 private:
  struct Route {
    std::uint32_t can_id = 0;
    bool extended = false;
    std::int32_t signal = -1;        // generic: index into signals_; CANaerospace: -1
    std::int32_t axis_binding = -1;  // index into axes_
    std::int32_t button_binding = -1;
    // rate limit (token bucket on the frames' own timestamps)
    double tokens = 0.0;
    rt::Nanos t_last_ns = 0;
    // CANaerospace message code tracking
    bool have_code = false;
    std::uint8_t last_code = 0;
  };
  bool admit(Route& r, rt::Nanos t) noexcept;
  void apply_axis(std::int32_t b, double v, rt::Nanos t, SourceOutput& out, SourceCounters& c) noexcept;

  CanProtocol protocol_;
  int node_;
  double rate_hz_;
  double burst_;
  std::vector<CanSignal> signals_;
  std::vector<AxisBinding> axes_;
  std::vector<ButtonBinding> buttons_;
  std::vector<Route> routes_;
  CanBusMonitor bus_;
};

}  // namespace hsim::hal
