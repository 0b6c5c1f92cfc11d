#pragma once
// What a rig file (config/rig/*.toml) describes, as plain data: the devices,
// how each is recognised (stable identity), and how its inputs map to the
// sample's channels with their calibration. Filled by config/rig_config.hpp,
// turned into sources by make_source() (inceptor_factory.hpp).
#include <cstdint>
#include <string>
#include <vector>

#include "hal/inceptors/inceptor_calibration.hpp"
#include "hal/inceptors/inceptor_sample.hpp"
#include "rt/time.hpp"

namespace hsim::hal {

enum class DeviceKind : std::uint8_t {
  kEvdev,          // /dev/input/event*, libevdev
  kHidraw,         // /dev/hidraw*, report descriptor parsed (or a configured layout)
  kCan,            // SocketCAN raw socket (CANaerospace or generic mapping)
  kUdp,            // the hsim UDP inceptor datagram (docs/udp-inceptor.md)
  kScripted,       // keyframes in virtual time (tests, automatic pilot, hands-off)
  kReplayCandump,  // a can-utils candump -l log, in virtual time
  kReplayEvdev,    // an evemu-record text file, in virtual time
};
const char* device_kind_name(DeviceKind k) noexcept;

// Stable identity of a device. Empty / zero fields match anything.
struct DeviceMatch {
  std::uint16_t vendor = 0;      // USB VID (evdev, hidraw)
  std::uint16_t product = 0;     // USB PID
  std::string serial;            // USB serial ("uniq" in evdev, HIDIOCGRAWUNIQ in hidraw)
  std::string name;              // device name substring
  std::string path;              // explicit node (/dev/input/event3); discouraged: not stable
  int can_node = -1;             // CANaerospace node id (0..255), -1 = any
  std::string describe() const;  // "044f:0402:SN123" or "node 12"
};

// Which raw input of a device an axis or button binding reads.
//   evdev:   ABS_* code (axes) or KEY_*/BTN_* code (buttons)
//   hidraw:  (usage page << 16) | usage for axes; button number (1-based,
//            usage page 9) for buttons; with a configured layout, the field index
//   can:     the CANaerospace identifier (400..), or the generic signal index
//   udp, scripted, replay: the Axis / Button number itself
struct AxisBinding {
  Axis axis = Axis::kCyclicX;
  std::uint32_t input = 0;
  std::string input_name;  // as written in the rig file (for messages and for writing it back)
  Calibration cal;
  double period_ms = 0.0;  // expected update period of this input; 0 = the device's
};

struct ButtonBinding {
  Button button = Button::kTrimRelease;
  std::uint32_t input = 0;
  std::string input_name;
  bool invert = false;  // normally closed switch
};

// A generic CAN signal (CANopen PDO entry, vendor frame).
struct CanSignal {
  std::string name;
  std::uint32_t can_id = 0;
  bool extended = false;  // 29-bit identifier
  std::uint32_t byte_offset = 0;
  std::uint32_t bit_offset = 0;   // 0..7, from the least significant bit of the extracted word
  std::uint32_t width_bits = 16;  // 1..32
  bool big_endian = false;
  bool is_signed = false;
  bool is_float = false;  // IEEE 754 binary32 (width_bits must be 32)
  double scale = 1.0;     // physical = raw * scale + offset
  double offset = 0.0;
  double valid_min = -1e300;  // physical values outside [valid_min, valid_max] are rejected
  double valid_max = 1e300;
};

// A hidraw report field layout for devices with an unusable descriptor.
struct HidLayoutField {
  std::uint8_t report_id = 0;    // 0 = reports carry no id byte
  std::uint32_t bit_offset = 0;  // from the start of the report data (after the id byte)
  std::uint32_t bit_size = 8;
  bool is_signed = false;
  std::int32_t logical_min = 0;
  std::int32_t logical_max = 255;
};

enum class CanProtocol : std::uint8_t { kCanAerospace, kGeneric };

struct DeviceSpec {
  std::string name;
  DeviceKind kind = DeviceKind::kScripted;
  DeviceMatch match;
  double period_ms = 10.0;  // expected update period (for staleness)
  bool required = true;     // a missing required device is a caution at start
  // evdev
  bool grab = false;
  // hidraw
  bool hid_use_layout = false;
  std::uint32_t hid_report_bytes = 0;  // expected input report length with a layout (0 = any)
  std::vector<HidLayoutField> hid_layout;
  // can
  std::string interface = "vcan0";
  CanProtocol protocol = CanProtocol::kCanAerospace;
  bool can_fd = true;
  std::vector<CanSignal> signals;
  double flood_max_hz = 0.0;  // per-identifier accepted rate; 0 = 4 x (1 / period), at least 1000 Hz
  // udp
  std::string bind_address = "127.0.0.1";
  std::uint16_t port = 47011;
  std::vector<std::string> peers;  // "addr" or "addr:port"; empty = loopback only
  // replay / scripted
  std::string file;
  double time_offset_s = 0.0;  // replay: shift of the recording's time (virtual s)

  std::vector<AxisBinding> axes;
  std::vector<ButtonBinding> buttons;
};

struct RigSpec {
  std::string name = "rig";
  std::string source_file;
  FailSafe failsafe = FailSafe::kHoldAttitude;
  double stale_periods = 3.0;      // stale after this many expected periods ...
  double stale_max_ms = 50.0;      // ... but never later than this
  double failed_after_ms = 500.0;  // failed (fail-safe) after this
  double rescan_ms = 250.0;        // how often unplugged devices are looked for
  std::vector<DeviceSpec> devices;
};

// The CANaerospace control identifiers (Stock Flight Systems, CANaerospace
// v1.7, normal operation data 300-1799).
inline constexpr std::uint32_t kCasPitchControl = 400;       // aft positive
inline constexpr std::uint32_t kCasRollControl = 401;        // right positive
inline constexpr std::uint32_t kCasYawControl = 403;         // pedals, right positive
inline constexpr std::uint32_t kCasCollectiveControl = 404;  // up positive

// Fills the default bindings a device kind implies when its rig entry lists
// none: CANaerospace 400/401/403/404 to the four axes, udp/scripted/replay
// identity. Leaves explicit bindings alone.
void add_default_bindings(DeviceSpec& d);

// Stale threshold of a channel with this expected period.
rt::Nanos stale_after_ns(const RigSpec& rig, double period_ms) noexcept;

}  // namespace hsim::hal
