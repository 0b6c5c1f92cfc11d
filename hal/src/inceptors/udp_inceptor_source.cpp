#include "hal/inceptors/udp_inceptor_source.hpp"

#include <arpa/inet.h>
#include <errno.h>
#include <fcntl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstring>
#include <stdexcept>

#include <fmt/format.h>

#include "hal/inceptors/inceptor_clock.hpp"

namespace hsim::hal {

bool parse_udp_peer(const std::string& text, UdpPeer& out) noexcept {
  std::string host = text;
  std::uint16_t port = 0;
  if (const auto colon = text.rfind(':'); colon != std::string::npos) {
    host = text.substr(0, colon);
    const std::string p = text.substr(colon + 1);
    if (p.empty() || p.size() > 5) return false;
    unsigned long v = 0;
    for (char ch : p) {
      if (ch < '0' || ch > '9') return false;
      v = v * 10 + static_cast<unsigned long>(ch - '0');
    }
    if (v == 0 || v > 65535) return false;
    port = static_cast<std::uint16_t>(v);
  }
  in_addr a{};
  if (inet_pton(AF_INET, host.c_str(), &a) != 1) return false;
  out.address = a.s_addr;
  out.port = port;
  return true;
}

UdpInceptorSource::UdpInceptorSource(const DeviceSpec& spec) : spec_(spec) {
  in_addr a{};
  if (inet_pton(AF_INET, spec.bind_address.c_str(), &a) != 1) {
    throw std::runtime_error(
        fmt::format("udp device {}: bind address '{}' is not an IPv4 address", spec.name, spec.bind_address));
  }
  bind_addr_ = a.s_addr;
  for (const std::string& p : spec.peers) {
    UdpPeer peer;
    if (!parse_udp_peer(p, peer)) throw std::runtime_error(fmt::format("udp device {}: bad peer '{}'", spec.name, p));
    if (!peers_.allow(peer))
      throw std::runtime_error(fmt::format("udp device {}: more than {} peers", spec.name, PeerFilter::kMaxPeers));
  }
  open_socket();
}

UdpInceptorSource::~UdpInceptorSource() {
  if (fd_ >= 0) ::close(fd_);
}

bool UdpInceptorSource::open_socket() {
  const int s = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (s < 0) {
    error_ = std::strerror(errno);
    return false;
  }
  const int on = 1;
  ::setsockopt(s, SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof on);
  ::setsockopt(s, SOL_SOCKET, SO_REUSEADDR, &on, sizeof on);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = bind_addr_;
  addr.sin_port = htons(spec_.port);
  if (::bind(s, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
    error_ = fmt::format("bind {}:{}: {}", spec_.bind_address, spec_.port, std::strerror(errno));
    ::close(s);
    return false;
  }
  socklen_t len = sizeof addr;
  ::getsockname(s, reinterpret_cast<sockaddr*>(&addr), &len);
  bound_port_ = ntohs(addr.sin_port);
  fd_ = s;
  error_.clear();
  return true;
}

bool UdpInceptorSource::reopen() {
  if (fd_ >= 0) return true;
  if (!open_socket()) return false;
  ++counters_.reconnects;
  return true;
}

PollStatus UdpInceptorSource::poll(SourceOutput& out, rt::Nanos now) noexcept {
  if (fd_ < 0) return PollStatus::kDisconnected;
  const rt::Nanos offset = realtime_minus_monotonic_ns();
  for (int n = 0; n < 256; ++n) {
    std::uint8_t buf[kUdpInceptorBytes + 8];
    alignas(cmsghdr) char control[128];
    sockaddr_in from{};
    iovec iov{buf, sizeof buf};
    msghdr msg{};
    msg.msg_name = &from;
    msg.msg_namelen = sizeof from;
    msg.msg_iov = &iov;
    msg.msg_iovlen = 1;
    msg.msg_control = control;
    msg.msg_controllen = sizeof control;
    const ssize_t got = ::recvmsg(fd_, &msg, MSG_DONTWAIT | MSG_TRUNC);
    if (got < 0) {
      if (errno == EAGAIN || errno == EWOULDBLOCK) break;
      if (errno == EINTR) continue;
      ++counters_.read_errors;
      return PollStatus::kError;
    }
    const rt::Nanos t_read = rt::monotonic_now();
    ++counters_.frames;
    if (!peers_.accept(from)) {
      ++counters_.rejected_peer;
      out.flags |= kStatusRejecting;
      continue;
    }
    rt::Nanos t_kernel = 0;
    for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
      if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SCM_TIMESTAMPNS) {
        timespec ts{};
        std::memcpy(&ts, CMSG_DATA(c), sizeof ts);
        t_kernel = realtime_to_monotonic(ts, offset);
      }
    }
    if (t_kernel == 0) {
      ++counters_.no_timestamp;
      t_kernel = t_read;
    }
    UdpInceptorDatagram d;
    const std::size_t len = (msg.msg_flags & MSG_TRUNC) != 0 ? sizeof buf + 1 : static_cast<std::size_t>(got);
    const DecodeResult r = decode_udp_inceptor(buf, len, d);
    if (r != DecodeResult::kOk) {
      switch (r) {
        case DecodeResult::kWrongLength: ++counters_.rejected_length; break;
        case DecodeResult::kWrongType: ++counters_.rejected_type; break;
        case DecodeResult::kNonFinite: ++counters_.rejected_nonfinite; break;
        default: ++counters_.rejected_range; break;
      }
      out.flags |= kStatusRejecting;
      continue;
    }
    if (have_seq_) {
      const auto diff = static_cast<std::int32_t>(d.sequence - last_seq_);
      if (diff <= 0 && diff > -1000) {
        ++counters_.rejected_sequence;  // duplicate or reordered
        continue;
      }
      if (diff > 1) counters_.sequence_gaps += static_cast<std::uint64_t>(diff - 1);
      if (diff <= -1000) ++counters_.reconnects;  // the sender restarted its count
    }
    have_seq_ = true;
    last_seq_ = d.sequence;
    last_transit_ns_ = t_kernel - d.send_time_ns;
    for (const AxisBinding& b : spec_.axes) {
      if (b.input >= kAxisCount || (d.valid_mask & (1u << b.input)) == 0) continue;
      out.set_axis(b.axis, b.cal.apply(d.axes[b.input]), t_kernel, d.axes[b.input]);
    }
    if ((d.valid_mask & kUdpValidButtons) != 0) {
      for (const ButtonBinding& b : spec_.buttons) {
        if (b.input >= kButtonCount) continue;
        out.set_button(b.button, ((d.buttons >> b.input) & 1U) != 0 ? !b.invert : b.invert, t_kernel);
      }
    }
    out.t_read_ns = t_read;
    ++counters_.accepted;
  }
  (void)now;
  return PollStatus::kOk;
}

std::string UdpInceptorSource::describe() const {
  if (fd_ < 0) return fmt::format("udp {}:{} not bound: {}", spec_.bind_address, spec_.port, error_);
  return fmt::format("udp {}:{} ({} peers{})", spec_.bind_address, bound_port_, peers_.peers(),
                     peers_.peers() == 0 ? ", loopback only" : "");
}

}  // namespace hsim::hal
