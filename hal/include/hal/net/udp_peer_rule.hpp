#pragma once
// The one rule every UDP socket of hsim that receives follows (config/rig/README.md,
// "What each link listens on"):
//
//  - it is bound to the address the rig file gives, by default 127.0.0.1; all
//    interfaces only when the file says "0.0.0.0";
//  - it takes datagrams only from its peers (the address, and the port when
//    the link knows it, of the device it talks to; with no peer configured,
//    loopback sources only), and counts every other datagram as rejected,
//    before decoding it.
//
// PeerFilter is the check, shared by the UDP inceptor (its `peers` list) and
// the rig links (hal::UdpEndpoint: the motion platform and the control
// loader, each with its one peer). Fixed storage, no allocation, noexcept.
#include <netinet/in.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

#include "hal/inceptors/rig_names.hpp"

namespace hsim::hal {

class PeerFilter {
 public:
  static constexpr std::size_t kMaxPeers = 16;
  // False when kMaxPeers are already allowed.
  bool allow(const UdpPeer& p) noexcept;
  // True if `from` may speak on this link; otherwise counts it and returns false.
  bool accept(const sockaddr_in& from) noexcept;
  std::size_t peers() const noexcept { return n_; }
  std::uint64_t rejected() const noexcept { return rejected_; }

 private:
  std::array<UdpPeer, kMaxPeers> peers_{};
  std::size_t n_ = 0;
  std::uint64_t rejected_ = 0;
};

// The reason a socket bound to `bind_address` cannot talk to `peer_host`
// (a loopback bind with a peer on another machine: the kernel would refuse
// every send), or "" when it can. Both numeric IPv4; a malformed one is a
// reason too.
std::string bind_reaches_peer(const std::string& bind_address, const std::string& peer_host);

}  // namespace hsim::hal
