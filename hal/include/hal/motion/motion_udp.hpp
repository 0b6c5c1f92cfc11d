#pragma once
// A small non-blocking UDP endpoint for the rig links (motion platform and
// control loader). IPv4. Follows hal/udp_peer_rule.hpp: bound to the given
// address (default 127.0.0.1, never all interfaces unless asked for with
// "0.0.0.0"); receive() returns only datagrams from the peer set with
// connect_to() and counts the others as rejected. Errors are returned, never
// thrown, on the periodic path; opening may fail with a message.
#include <netinet/in.h>

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include "hal/net/udp_peer_rule.hpp"

namespace hsim::hal {

class UdpEndpoint {
 public:
  static constexpr int kMaxReadsPerCall = 64;
  UdpEndpoint() = default;
  ~UdpEndpoint();
  UdpEndpoint(const UdpEndpoint&) = delete;
  UdpEndpoint& operator=(const UdpEndpoint&) = delete;

  // Binds to bind_host:bind_port (port 0 = any); "" binds 127.0.0.1. Returns
  // an empty string on success, else the reason.
  std::string open(const std::string& bind_host, std::uint16_t bind_port);
  // Sets the peer: the destination of send() and the only source receive()
  // takes (its address and port); refuses a peer the bound address cannot
  // reach (hal::bind_reaches_peer).
  std::string connect_to(const std::string& host, std::uint16_t port);
  bool send(std::span<const std::uint8_t> data) noexcept;
  bool send_to(std::span<const std::uint8_t> data, const sockaddr_in& to) noexcept;
  // Non-blocking: returns bytes of the next datagram from the peer (without
  // a peer: from a loopback source), 0 if none is pending, -1 on error;
  // datagrams from elsewhere are read, counted in rejected() and dropped.
  // Reads at most kMaxReadsPerCall datagrams per call (0 after that).
  long receive(std::span<std::uint8_t> buf, sockaddr_in* from = nullptr) noexcept;
  std::uint64_t rejected() const noexcept { return filter_.rejected(); }
  // Another source receive() takes, for an endpoint that answers whoever
  // of its allowed hosts speaks (tools/rig-sim); false when the list is full.
  bool allow(const UdpPeer& p) noexcept { return filter_.allow(p); }
  std::uint16_t local_port() const noexcept;
  int fd() const noexcept { return fd_; }
  void close() noexcept;

 private:
  int fd_ = -1;
  std::string bound_host_;
  sockaddr_in dest_{};
  bool has_dest_ = false;
  PeerFilter filter_;
};

}  // namespace hsim::hal
