#include "hal/net/udp_peer_rule.hpp"

#include <arpa/inet.h>

namespace hsim::hal {

namespace {
bool loopback(in_addr_t network_order) noexcept { return (ntohl(network_order) >> 24) == 127; }
}  // namespace

bool PeerFilter::allow(const UdpPeer& p) noexcept {
  if (n_ == peers_.size()) return false;
  peers_[n_++] = p;
  return true;
}

bool PeerFilter::accept(const sockaddr_in& from) noexcept {
  if (from.sin_family == AF_INET) {
    if (n_ == 0 && loopback(from.sin_addr.s_addr)) return true;
    for (std::size_t i = 0; i < n_; ++i) {
      const UdpPeer& p = peers_[i];
      if (p.address == from.sin_addr.s_addr && (p.port == 0 || p.port == ntohs(from.sin_port))) return true;
    }
  }
  ++rejected_;
  return false;
}

std::string bind_reaches_peer(const std::string& bind_address, const std::string& peer_host) {
  in_addr b{}, p{};
  if (inet_pton(AF_INET, bind_address.c_str(), &b) != 1)
    return "bind address \"" + bind_address + "\" is not a numeric IPv4 address";
  if (inet_pton(AF_INET, peer_host.c_str(), &p) != 1) return "\"" + peer_host + "\" is not a numeric IPv4 address";
  if (loopback(b.s_addr) && !loopback(p.s_addr)) {
    return "the peer " + peer_host + " is not on this machine but the link is bound to " + bind_address +
           ": give bind_address, this machine's address on the peer's network (\"0.0.0.0\" for all interfaces)";
  }
  return {};
}

}  // namespace hsim::hal
