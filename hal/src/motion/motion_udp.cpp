#include "hal/motion/motion_udp.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace hsim::hal {

namespace {
bool resolve(const std::string& host, std::uint16_t port, sockaddr_in& a) {
  std::memset(&a, 0, sizeof a);
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  const std::string h = host.empty() || host == "localhost" ? "127.0.0.1" : host;
  return inet_pton(AF_INET, h.c_str(), &a.sin_addr) == 1;
}
}  // namespace

UdpEndpoint::~UdpEndpoint() { close(); }

void UdpEndpoint::close() noexcept {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

std::string UdpEndpoint::open(const std::string& bind_host, std::uint16_t bind_port) {
  close();
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd_ < 0) return std::string("socket: ") + std::strerror(errno);
  sockaddr_in a{};
  bound_host_ = bind_host.empty() ? "127.0.0.1" : bind_host;
  if (!resolve(bind_host, bind_port, a)) return "bad bind address '" + bind_host + "' (IPv4 dotted quad expected)";
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0) {
    const std::string e =
        std::string("bind ") + bind_host + ":" + std::to_string(bind_port) + ": " + std::strerror(errno);
    close();
    return e;
  }
  return {};
}

std::string UdpEndpoint::connect_to(const std::string& host, std::uint16_t port) {
  if (!resolve(host, port, dest_)) return "bad destination address '" + host + "'";
  const std::string peer = host == "localhost" ? "127.0.0.1" : host;
  if (bound_host_ != "0.0.0.0") {
    if (std::string e = bind_reaches_peer(bound_host_, peer); !e.empty()) return e;
  }
  has_dest_ = true;
  filter_ = PeerFilter{};
  filter_.allow({dest_.sin_addr.s_addr, port});
  return {};
}

bool UdpEndpoint::send(std::span<const std::uint8_t> data) noexcept { return has_dest_ && send_to(data, dest_); }

bool UdpEndpoint::send_to(std::span<const std::uint8_t> data, const sockaddr_in& to) noexcept {
  const ssize_t n =
      ::sendto(fd_, data.data(), data.size(), MSG_DONTWAIT, reinterpret_cast<const sockaddr*>(&to), sizeof to);
  return n == static_cast<ssize_t>(data.size());
}

long UdpEndpoint::receive(std::span<std::uint8_t> buf, sockaddr_in* from) noexcept {
  sockaddr_in src{};
  socklen_t len = sizeof src;
  // At most kMaxReadsPerCall datagrams (strangers' included) per call, so
  // that a flood cannot hold a periodic task in recvfrom.
  for (int reads = 0; reads < kMaxReadsPerCall; ++reads) {
    len = sizeof src;
    const ssize_t n = ::recvfrom(fd_, buf.data(), buf.size(), MSG_DONTWAIT, reinterpret_cast<sockaddr*>(&src), &len);
    if (n < 0) return (errno == EAGAIN || errno == EWOULDBLOCK) ? 0 : -1;
    if (!filter_.accept(src)) continue;  // not the peer: counted, dropped before decoding
    if (from != nullptr) *from = src;
    return static_cast<long>(n);
  }
  return 0;
}

std::uint16_t UdpEndpoint::local_port() const noexcept {
  sockaddr_in a{};
  socklen_t len = sizeof a;
  if (::getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len) != 0) return 0;
  return ntohs(a.sin_port);
}

}  // namespace hsim::hal
