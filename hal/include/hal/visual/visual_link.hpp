#pragma once
// Sends each visual frame to every configured image generator, in several
// protocols at once, without ever blocking the calling task.
//
// One UDP socket per destination, connect()ed so that the kernel reports an
// absent receiver (ICMP port unreachable -> ECONNREFUSED on a later send), in
// non-blocking mode and sent with MSG_DONTWAIT: a full socket buffer is a
// dropped datagram (EAGAIN, counted), never a wait. All packet buffers are
// members built at construction; send() allocates nothing, takes no lock and
// makes one send() system call per datagram.
//
// Construction (not real-time) throws VisualLinkError naming the destination.
#include <array>
#include <atomic>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "hal/visual/visual_codec.hpp"
#include "hal/visual/visual_frame.hpp"
#include "hal/visual/visual_scene.hpp"

namespace hsim::hal {

enum class VisualProtocol : std::uint8_t {
  kHsimVisual,      // "hsim-visual": docs/hsim-visual.md
  kFlightGearFdm,   // "flightgear-fdm": FGNetFDM v24, the helicopter
  kFlightGearShip,  // "flightgear-ship": FlightGear multiplayer position message, the ship
  kXPlane,          // "xplane": VEHX (helicopter, ship) and DREF (rotor, controls, overrides)
};
// Parses the rig-file name of a protocol; false if unknown.
bool parse_visual_protocol(std::string_view name, VisualProtocol& out) noexcept;
const char* to_string(VisualProtocol p) noexcept;

struct VisualDestination {
  VisualProtocol protocol = VisualProtocol::kHsimVisual;
  std::string host = "127.0.0.1";  // numeric IPv4 address
  std::uint16_t port = 0;
  // One frame in N goes to this destination (frames 0, N, 2N, ...): for an
  // image generator that draws fewer frames per second than the visual rate
  // and would otherwise fall behind (FlightGear reads one packet per frame).
  std::uint32_t every_frames = 1;
};

struct VisualLinkConfig {
  std::vector<VisualDestination> destinations;  // sent in this order every frame
  // flightgear-ship
  std::string fg_ship_callsign = "SHIP";
  std::string fg_ship_model;  // path relative to FG_ROOT; required for flightgear-ship
  // xplane
  std::int32_t xplane_ship_index = 1;                // X-Plane aircraft slot for the ship; -1 = do not send the ship
  std::uint32_t xplane_override_period_frames = 64;  // re-send override_planepath etc. every N frames
  int send_buffer_bytes = 0;                         // SO_SNDBUF; 0 = kernel default
  // hsim-visual: the scene datagram (set_scene) follows the frame datagram
  // every this many frames sent to the destination (16: four times a second
  // at the default 64 Hz), so a viewer started late learns the scene quickly.
  std::uint32_t scene_period_frames = 16;
};

class VisualLinkError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Counters of one destination. Written only by the sending thread (relaxed
// atomics so that a status line may read them while it runs).
struct VisualDestinationStats {
  std::atomic<std::uint64_t> datagrams_sent{0};
  std::atomic<std::uint64_t> dropped_would_block{0};  // EAGAIN / EWOULDBLOCK / ENOBUFS: socket buffer full
  std::atomic<std::uint64_t> dropped_refused{0};      // ECONNREFUSED: nobody listening at the destination
  std::atomic<std::uint64_t> errors{0};               // anything else (network unreachable, ...)
  std::atomic<int> last_errno{0};
};

struct VisualSendResult {
  std::int64_t first_send_begin_ns = 0;  // just before the first send() (written into hsim-visual as visual_send_ns)
  std::int64_t first_send_end_ns = 0;    // first send() returned: the first datagram has left the socket
  std::int64_t last_send_end_ns = 0;
  std::uint32_t datagrams_sent = 0;
  std::uint32_t datagrams_dropped = 0;
};

class VisualLink {
 public:
  explicit VisualLink(const VisualLinkConfig& config);
  ~VisualLink();
  VisualLink(const VisualLink&) = delete;
  VisualLink& operator=(const VisualLink&) = delete;

  // Encodes and sends the frame to every destination. Never blocks; never
  // allocates; timestamps with CLOCK_MONOTONIC.
  VisualSendResult send(const VisualFrame& frame) noexcept;

  // The scene description sent to hsim-visual destinations from the next
  // frame on (encoded here, once; a changed scene is encoded again). Never
  // blocks, never allocates: may be called from the periodic path.
  void set_scene(const VisualScene& scene) noexcept;
  bool has_scene() const noexcept { return scene_.size != 0; }

  std::size_t destination_count() const noexcept { return dest_.size(); }
  const VisualDestination& destination(std::size_t i) const noexcept { return dest_[i].where; }
  const VisualDestinationStats& stats(std::size_t i) const noexcept { return dest_[i].stats; }
  std::uint64_t frames() const noexcept { return frames_; }

 private:
  struct Packet {
    std::array<std::byte, kMaxVisualDatagramBytes> bytes{};
    std::size_t size = 0;
  };
  // X-Plane DREF values sent every frame.
  enum DrefSlot : std::size_t { kDrefRotorAngle, kDrefYokePitch, kDrefYokeRoll, kDrefYokeHeading, kDrefCount };
  // X-Plane's clock, sent with the overrides (every override period) when the
  // frame has a UTC: the scenario's time of day instead of the PC's.
  enum ClockSlot : std::size_t { kClockUseSystemTime, kClockDateDays, kClockZuluSec, kClockCount };
  struct Destination {
    VisualDestination where;
    int fd = -1;
    std::uint64_t frames_sent = 0;  // frames this destination was sent
    VisualDestinationStats stats;
    Packet pose;  // hsim-visual, FGNetFDM, FG MP or VEHX (heli)
    Packet ship;  // VEHX (ship), xplane only
    std::array<Packet, kDrefCount> drefs{};
    std::array<Packet, 2> overrides{};        // override_planepath[0], prop_disc/override[0]
    std::array<Packet, kClockCount> clock{};  // use_system_time, local_date_days, zulu_time_sec
  };

  void open_sockets();
  // Returns true if sent. Updates the counters and the result.
  bool transmit(Destination& d, const Packet& p, VisualSendResult& r) noexcept;

  VisualLinkConfig config_;
  FgMpIdentity fg_ship_id_{};
  std::vector<Destination> dest_;  // sized once in the constructor
  Packet scene_;                   // hsim-visual-scene; size 0 until set_scene
  std::uint64_t frames_ = 0;
};

}  // namespace hsim::hal
