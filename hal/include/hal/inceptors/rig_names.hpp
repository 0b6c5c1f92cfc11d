#pragma once
// How a rig file names what the backends read: evdev event codes (by name
// or number, with their ranges) and the IPv4 peers of a UDP device. The rig
// reader (config/) checks a file with these alone, without the backends.
#include <netinet/in.h>

#include <cstddef>
#include <cstdint>
#include <string>

namespace hsim::hal {

// Codes from linux/input-event-codes.h (kept here so this file needs no libevdev).
inline constexpr std::uint16_t kEvSyn = 0x00;
inline constexpr std::uint16_t kEvKey = 0x01;
inline constexpr std::uint16_t kEvAbs = 0x03;
inline constexpr std::uint16_t kSynReport = 0;
inline constexpr std::uint16_t kSynDropped = 3;
inline constexpr std::size_t kAbsCount = 0x40;
inline constexpr std::size_t kKeyCount = 0x300;

// Resolves "ABS_X", "BTN_TRIGGER", "KEY_A" or a number to an event code (libevdev's names).
bool evdev_code_from_name(std::uint16_t type, const std::string& name, std::uint32_t& code) noexcept;

struct UdpPeer {
  in_addr_t address = 0;   // network order
  std::uint16_t port = 0;  // host order, 0 = any
};
// "127.0.0.1" or "10.0.0.5:47012"; false if malformed.
bool parse_udp_peer(const std::string& text, UdpPeer& out) noexcept;

}  // namespace hsim::hal
