#pragma once
// UDP inceptor backend: the hsim datagram (docs/udp-inceptor.md) from a
// networked inceptor or an instructor station. Bound to loopback unless the
// rig says otherwise; datagrams from peers not in the rig are rejected.
#include <netinet/in.h>

#include <cstdint>
#include <string>
#include <vector>

#include "hal/inceptors/inceptor_source.hpp"
#include "hal/inceptors/rig_names.hpp"
#include "hal/net/udp_peer_rule.hpp"
#include "hal/inceptors/udp_inceptor_datagram.hpp"

namespace hsim::hal {

class UdpInceptorSource final : public InceptorSource {
 public:
  explicit UdpInceptorSource(const DeviceSpec& spec);  // throws std::runtime_error (bad address)
  ~UdpInceptorSource() override;
  int fd() const noexcept override { return fd_; }
  PollStatus poll(SourceOutput& out, rt::Nanos now) noexcept override;
  bool reopen() override;
  std::string describe() const override;
  std::uint16_t bound_port() const noexcept { return bound_port_; }
  // Sender time minus our receive time of the last datagram (meaningful when
  // the sender shares this host's CLOCK_MONOTONIC, e.g. on loopback).
  rt::Nanos last_transit_ns() const noexcept { return last_transit_ns_; }

 private:
  bool open_socket();
  DeviceSpec spec_;
  PeerFilter peers_;  // hal/udp_peer_rule.hpp: the same rule as the rig links
  in_addr_t bind_addr_ = 0;
  int fd_ = -1;
  std::uint16_t bound_port_ = 0;
  bool have_seq_ = false;
  std::uint32_t last_seq_ = 0;
  rt::Nanos last_transit_ns_ = 0;
  std::string error_;
};

}  // namespace hsim::hal
