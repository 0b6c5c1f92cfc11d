#include "viewer/link.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <ctime>
#include <span>

#include <fmt/format.h>

#include "hal/visual/visual_codec.hpp"
#include "rt/time.hpp"

namespace hsim::viewer {

const char* to_string(LinkState s) noexcept {
  switch (s) {
    case LinkState::kWaiting: return "waiting";
    case LinkState::kLive: return "live";
    case LinkState::kLost: return "lost";
  }
  return "?";
}

Datagram classify(const std::byte* data, std::size_t size, hal::VisualFrame& frame, hal::VisualScene& scene) noexcept {
  const std::span<const std::byte> d(data, size);
  if (size >= 4 && std::memcmp(data, hal::kHsimSceneMagic.data(), 4) == 0) {
    switch (hal::decode_hsim_scene(d, scene)) {
      case hal::SceneDecodeStatus::kOk: return Datagram::kScene;
      case hal::SceneDecodeStatus::kBadVersion: return Datagram::kBadVersion;
      case hal::SceneDecodeStatus::kBadLength: return Datagram::kBadLength;
      case hal::SceneDecodeStatus::kBadValue: return Datagram::kBadValue;
      case hal::SceneDecodeStatus::kTooShort:
      case hal::SceneDecodeStatus::kBadMagic: return Datagram::kBadMagic;
    }
  }
  switch (hal::decode_hsim_visual(d, frame)) {
    case hal::HsimDecodeStatus::kOk: return Datagram::kFrame;
    case hal::HsimDecodeStatus::kBadVersion: return Datagram::kBadVersion;
    case hal::HsimDecodeStatus::kBadLength: return Datagram::kBadLength;
    case hal::HsimDecodeStatus::kTooShort:
    case hal::HsimDecodeStatus::kBadMagic: break;
  }
  return Datagram::kBadMagic;
}

Link::Link(const std::string& host, std::uint16_t port) : address_(host), port_(port) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  if (inet_pton(AF_INET, host.c_str(), &a.sin_addr) != 1) {
    throw LinkError(fmt::format("hsim view: listen address \"{}\" is not a numeric IPv4 address", host));
  }
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd_ < 0) throw LinkError(fmt::format("hsim view: socket: {}", std::strerror(errno)));
  const int buf = 1 << 20;
  ::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &buf, sizeof buf);
  const int on = 1;
  ::setsockopt(fd_, SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof on);  // the kernel's receive time
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0) {
    const int e = errno;
    ::close(fd_);
    fd_ = -1;
    throw LinkError(
        fmt::format("hsim view: cannot listen on {}:{}: {}{}", host, port, std::strerror(e),
                    e == EADDRINUSE ? " (another viewer or image generator has the port: --listen another)" : ""));
  }
  socklen_t len = sizeof a;
  if (::getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len) == 0) port_ = ntohs(a.sin_port);
}

Link::~Link() {
  if (fd_ >= 0) ::close(fd_);
}

void Link::accept(const std::byte* data, std::size_t size, std::int64_t rx_ns) noexcept {
  hal::VisualFrame f;
  hal::VisualScene s;
  switch (classify(data, size, f, s)) {
    case Datagram::kFrame:
      // A frame older than the one shown, while frames come (UDP may
      // reorder), is not drawn; after a silence it is: a new run's sequence
      // starts again from 1.
      if (counters_.frames > 0 && f.seq <= frame_.seq && rx_ns - frame_rx_ns_ <= kLostAfterNs) {
        ++counters_.stale;
        return;
      }
      ++counters_.frames;
      frame_ = f;
      frame_rx_ns_ = rx_ns;
      return;
    case Datagram::kScene:
      if (counters_.scenes == 0 || s.run_id != scene_.run_id || s.revision != scene_.revision) ++scene_changes_;
      ++counters_.scenes;
      scene_ = s;
      return;
    case Datagram::kBadMagic: ++counters_.bad_magic; return;
    case Datagram::kBadVersion: ++counters_.bad_version; return;
    case Datagram::kBadLength: ++counters_.bad_length; return;
    case Datagram::kBadValue: ++counters_.bad_value; return;
  }
}

int Link::poll() noexcept {
  alignas(8) std::array<std::byte, 2048> buf;
  alignas(cmsghdr) std::array<char, CMSG_SPACE(sizeof(timespec))> control;
  const std::uint64_t before = counters_.frames;
  // The kernel's receive time is on CLOCK_REALTIME: moved to CLOCK_MONOTONIC
  // by the offset between the two clocks read now (the offset drifts by
  // microseconds per second at most under NTP slewing).
  timespec rt_now{}, mono_now{};
  ::clock_gettime(CLOCK_REALTIME, &rt_now);
  ::clock_gettime(CLOCK_MONOTONIC, &mono_now);
  const std::int64_t realtime_to_mono =
      (mono_now.tv_sec - rt_now.tv_sec) * 1'000'000'000LL + (mono_now.tv_nsec - rt_now.tv_nsec);
  for (int i = 0; i < 4096; ++i) {
    iovec iov{buf.data(), buf.size()};
    msghdr m{};
    m.msg_iov = &iov;
    m.msg_iovlen = 1;
    m.msg_control = control.data();
    m.msg_controllen = control.size();
    const ssize_t n = ::recvmsg(fd_, &m, MSG_DONTWAIT | MSG_TRUNC);
    if (n < 0) break;
    // MSG_TRUNC gives a longer datagram's real size: longer than any of ours.
    if (static_cast<std::size_t>(n) > buf.size()) {
      ++counters_.bad_length;
      continue;
    }
    std::int64_t rx = rt::monotonic_now();
    for (cmsghdr* c = CMSG_FIRSTHDR(&m); c != nullptr; c = CMSG_NXTHDR(&m, c)) {
      if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SCM_TIMESTAMPNS) {
        timespec ts{};
        std::memcpy(&ts, CMSG_DATA(c), sizeof ts);
        rx = ts.tv_sec * 1'000'000'000LL + ts.tv_nsec + realtime_to_mono;
      }
    }
    accept(buf.data(), static_cast<std::size_t>(n), rx);
  }
  return static_cast<int>(counters_.frames - before);
}

LinkState Link::state(std::int64_t now_ns) const noexcept {
  if (counters_.frames == 0) return LinkState::kWaiting;
  return now_ns - frame_rx_ns_ > kLostAfterNs ? LinkState::kLost : LinkState::kLive;
}

}  // namespace hsim::viewer
