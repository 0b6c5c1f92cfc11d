#pragma once
// What the viewer receives: hsim-visual frames and scene datagrams on one UDP
// port (docs/hsim-visual.md), drained without blocking once per drawn frame.
// Anything else that arrives is counted by its reason and ignored; the link
// is "waiting" until the first frame, "live" while frames come, and "lost"
// when none came for kLostAfterNs (the last picture then stays, frozen).
#include <cstdint>
#include <stdexcept>
#include <string>

#include "hal/visual/visual_frame.hpp"
#include "hal/visual/visual_scene.hpp"

namespace hsim::viewer {

class LinkError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class LinkState : std::uint8_t { kWaiting, kLive, kLost };
const char* to_string(LinkState s) noexcept;

struct LinkCounters {
  std::uint64_t frames = 0;     // hsim-visual frames accepted
  std::uint64_t scenes = 0;     // scene datagrams accepted
  std::uint64_t bad_magic = 0;  // neither HSVF nor HSVD (or shorter than a header)
  std::uint64_t bad_version = 0;
  std::uint64_t bad_length = 0;
  std::uint64_t bad_value = 0;  // a scene with a name without NUL, a NaN, ...
  std::uint64_t stale = 0;      // a frame older than the newest (reordered): not shown
  std::uint64_t rejected() const noexcept { return bad_magic + bad_version + bad_length + bad_value; }
};

// One datagram's verdict (pure: for the tests and the fuzzer).
enum class Datagram : std::uint8_t { kFrame, kScene, kBadMagic, kBadVersion, kBadLength, kBadValue };
Datagram classify(const std::byte* data, std::size_t size, hal::VisualFrame& frame, hal::VisualScene& scene) noexcept;

class Link {
 public:
  static constexpr std::int64_t kLostAfterNs = 100'000'000;  // 100 ms without a frame

  // Binds host:port (numeric IPv4; "0.0.0.0" for every interface: a viewer on
  // another PC than hsim). Throws LinkError naming the address and the reason.
  Link(const std::string& host, std::uint16_t port);
  ~Link();
  Link(const Link&) = delete;
  Link& operator=(const Link&) = delete;

  // Reads every datagram waiting; returns the number of new frames. Each
  // frame's receive time is the kernel's (SO_TIMESTAMPNS), on CLOCK_MONOTONIC:
  // when it arrived, not when the drawing loop came to read it.
  int poll() noexcept;
  // Feeds one datagram as if received at `rx_ns` (tests, replays).
  void accept(const std::byte* data, std::size_t size, std::int64_t rx_ns) noexcept;

  LinkState state(std::int64_t now_ns) const noexcept;
  bool has_frame() const noexcept { return counters_.frames > 0; }
  bool has_scene() const noexcept { return counters_.scenes > 0; }
  const hal::VisualFrame& frame() const noexcept { return frame_; }
  std::int64_t frame_rx_ns() const noexcept { return frame_rx_ns_; }
  const hal::VisualScene& scene() const noexcept { return scene_; }
  // +1 whenever the scene changes (a new run or revision): the viewer rebuilds its sea and meshes.
  std::uint64_t scene_changes() const noexcept { return scene_changes_; }
  const LinkCounters& counters() const noexcept { return counters_; }
  const std::string& address() const noexcept { return address_; }
  std::uint16_t port() const noexcept { return port_; }

 private:
  int fd_ = -1;
  std::string address_;
  std::uint16_t port_ = 0;
  hal::VisualFrame frame_{};
  std::int64_t frame_rx_ns_ = 0;
  hal::VisualScene scene_{};
  std::uint64_t scene_changes_ = 0;
  LinkCounters counters_{};
};

}  // namespace hsim::viewer
