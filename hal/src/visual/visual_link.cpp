#include "hal/visual/visual_link.hpp"

#include <arpa/inet.h>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <fcntl.h>
#include <netinet/in.h>
#include <numbers>
#include <sys/socket.h>
#include <unistd.h>

#include "rt/time.hpp"

namespace hsim::hal {

namespace {

struct ProtocolName {
  VisualProtocol protocol;
  const char* name;
};
constexpr ProtocolName kProtocolNames[] = {
    {VisualProtocol::kHsimVisual, "hsim-visual"},
    {VisualProtocol::kFlightGearFdm, "flightgear-fdm"},
    {VisualProtocol::kFlightGearShip, "flightgear-ship"},
    {VisualProtocol::kXPlane, "xplane"},
};

// X-Plane datarefs (X-Plane DataRefs.txt). The angle of the first "prop"
// carries the main rotor azimuth; it is only drawn from the dataref while
// prop_disc/override is set.
constexpr const char* kDrefPaths[] = {
    "sim/flightmodel2/engines/prop_rotation_angle_deg[0]",
    "sim/joystick/yoke_pitch_ratio",
    "sim/joystick/yoke_roll_ratio",
    "sim/joystick/yoke_heading_ratio",
};
constexpr const char* kOverridePaths[] = {
    "sim/operation/override/override_planepath[0]",
    "sim/flightmodel2/engines/prop_disc/override[0]",
};
// X-Plane's clock: off the PC's clock, then the day of the year (0 = 1
// January) and the seconds since midnight UTC.
constexpr const char* kClockPaths[] = {
    "sim/time/use_system_time",
    "sim/time/local_date_days",
    "sim/time/zulu_time_sec",
};

// Day of the year (0 = 1 January) and seconds since midnight of a UTC.
void utc_day_and_second(double utc_s, int& day_of_year, double& second_of_day) noexcept {
  using namespace std::chrono;
  const double day = std::floor(utc_s / 86400.0);
  second_of_day = utc_s - day * 86400.0;
  const sys_days d{days{static_cast<int>(day)}};
  const year_month_day ymd{d};
  day_of_year = static_cast<int>((d - sys_days{ymd.year() / January / 1}).count());
}

std::string describe(const VisualDestination& d) {
  return std::string(to_string(d.protocol)) + " -> " + d.host + ":" + std::to_string(d.port);
}

template <std::size_t N>
std::span<std::byte, N> first(std::array<std::byte, kMaxVisualDatagramBytes>& a) noexcept {
  static_assert(N <= kMaxVisualDatagramBytes);
  return std::span<std::byte, N>(a.data(), N);
}

}  // namespace

bool parse_visual_protocol(std::string_view name, VisualProtocol& out) noexcept {
  for (const auto& p : kProtocolNames) {
    if (name == p.name) {
      out = p.protocol;
      return true;
    }
  }
  return false;
}

const char* to_string(VisualProtocol p) noexcept {
  for (const auto& n : kProtocolNames) {
    if (n.protocol == p) return n.name;
  }
  return "?";
}

VisualLink::VisualLink(const VisualLinkConfig& config) : config_(config), dest_(config.destinations.size()) {
  bool need_ship_id = false;
  for (const auto& d : config.destinations) need_ship_id |= d.protocol == VisualProtocol::kFlightGearShip;
  if (need_ship_id) {
    if (config.fg_ship_model.empty())
      throw VisualLinkError("flightgear-ship: a ship model path (relative to FG_ROOT) is required");
    if (!fg_ship_id_.set(config.fg_ship_callsign, config.fg_ship_model))
      throw VisualLinkError("flightgear-ship: callsign must be at most 7 characters and the model path at most 95");
  }
  try {
    open_sockets();
  } catch (...) {
    for (auto& d : dest_) {  // the destructor does not run for a throwing constructor
      if (d.fd >= 0) ::close(d.fd);
      d.fd = -1;
    }
    throw;
  }
}

void VisualLink::open_sockets() {
  for (std::size_t i = 0; i < dest_.size(); ++i) {
    Destination& d = dest_[i];
    d.where = config_.destinations[i];
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_port = htons(d.where.port);
    if (d.where.port == 0) throw VisualLinkError(describe(d.where) + ": port must be 1..65535");
    if (d.where.every_frames == 0) throw VisualLinkError(describe(d.where) + ": every_frames must be >= 1");
    if (inet_pton(AF_INET, d.where.host.c_str(), &addr.sin_addr) != 1)
      throw VisualLinkError(describe(d.where) + ": host must be a numeric IPv4 address");
    d.fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
    if (d.fd < 0) throw VisualLinkError(describe(d.where) + ": socket: " + std::strerror(errno));
    if (config_.send_buffer_bytes > 0) {
      const int sz = config_.send_buffer_bytes;
      if (::setsockopt(d.fd, SOL_SOCKET, SO_SNDBUF, &sz, sizeof sz) != 0)
        throw VisualLinkError(describe(d.where) + ": SO_SNDBUF: " + std::strerror(errno));
    }
    // connect() fixes the peer, so an ICMP "port unreachable" comes back as
    // ECONNREFUSED and is counted instead of silently lost.
    if (::connect(d.fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0)
      throw VisualLinkError(describe(d.where) + ": connect: " + std::strerror(errno));
    if (d.where.protocol == VisualProtocol::kXPlane) {
      for (std::size_t k = 0; k < kDrefCount; ++k)
        d.drefs[k].size = encode_dref(0.0f, kDrefPaths[k], first<kXPlaneDrefBytes>(d.drefs[k].bytes));
      for (std::size_t k = 0; k < d.overrides.size(); ++k)
        d.overrides[k].size = encode_dref(1.0f, kOverridePaths[k], first<kXPlaneDrefBytes>(d.overrides[k].bytes));
      for (std::size_t k = 0; k < d.clock.size(); ++k)
        d.clock[k].size = encode_dref(0.0f, kClockPaths[k], first<kXPlaneDrefBytes>(d.clock[k].bytes));
    }
  }
}

VisualLink::~VisualLink() {
  for (auto& d : dest_) {
    if (d.fd >= 0) ::close(d.fd);
  }
}

bool VisualLink::transmit(Destination& d, const Packet& p, VisualSendResult& r) noexcept {
  const bool first_of_frame = r.datagrams_sent + r.datagrams_dropped == 0;
  const ssize_t n = ::send(d.fd, p.bytes.data(), p.size, MSG_DONTWAIT | MSG_NOSIGNAL);
  const std::int64_t t_end = rt::monotonic_now();
  if (first_of_frame) r.first_send_end_ns = t_end;
  r.last_send_end_ns = t_end;
  auto bump = [](std::atomic<std::uint64_t>& c) {
    c.store(c.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
  };
  if (n == static_cast<ssize_t>(p.size)) {
    bump(d.stats.datagrams_sent);
    ++r.datagrams_sent;
    return true;
  }
  const int e = n < 0 ? errno : EMSGSIZE;
  d.stats.last_errno.store(e, std::memory_order_relaxed);
  if (e == EAGAIN || e == EWOULDBLOCK || e == ENOBUFS) {
    bump(d.stats.dropped_would_block);
  } else if (e == ECONNREFUSED) {
    bump(d.stats.dropped_refused);
  } else {
    bump(d.stats.errors);
  }
  ++r.datagrams_dropped;
  return false;
}

void VisualLink::set_scene(const VisualScene& scene) noexcept {
  scene_.size = encode_hsim_scene(scene, first<kHsimSceneBytes>(scene_.bytes));
}

VisualSendResult VisualLink::send(const VisualFrame& f) noexcept {
  VisualSendResult r;
  constexpr double kDegPerRad = 180.0 / std::numbers::pi;
  for (Destination& d : dest_) {
    if (frames_ % d.where.every_frames != 0) continue;
    const bool refresh_overrides =
        config_.xplane_override_period_frames > 0 && d.frames_sent % config_.xplane_override_period_frames == 0;
    ++d.frames_sent;
    switch (d.where.protocol) {
      case VisualProtocol::kHsimVisual: {
        auto buf = first<kHsimVisualBytes>(d.pose.bytes);
        d.pose.size = encode_hsim_visual(f, buf);
        const std::int64_t t = rt::monotonic_now();
        if (r.first_send_begin_ns == 0) r.first_send_begin_ns = t;
        set_hsim_visual_send_time(buf, t);
        transmit(d, d.pose, r);
        if (scene_.size != 0 && config_.scene_period_frames > 0 &&
            (d.frames_sent - 1) % config_.scene_period_frames == 0) {
          transmit(d, scene_, r);
        }
        break;
      }
      case VisualProtocol::kFlightGearFdm:
        d.pose.size = encode_fgnetfdm(f, first<kFgNetFdmBytes>(d.pose.bytes));
        if (r.first_send_begin_ns == 0) r.first_send_begin_ns = rt::monotonic_now();
        transmit(d, d.pose, r);
        break;
      case VisualProtocol::kFlightGearShip:
        d.pose.size = encode_fg_mp_ship(f, fg_ship_id_, first<kFgMpShipBytes>(d.pose.bytes));
        if (r.first_send_begin_ns == 0) r.first_send_begin_ns = rt::monotonic_now();
        transmit(d, d.pose, r);
        break;
      case VisualProtocol::kXPlane: {
        d.pose.size = encode_vehx(vehx_heli(f), first<kXPlaneVehxBytes>(d.pose.bytes));
        if (r.first_send_begin_ns == 0) r.first_send_begin_ns = rt::monotonic_now();
        transmit(d, d.pose, r);
        if (config_.xplane_ship_index >= 0) {
          d.ship.size = encode_vehx(vehx_ship(f, config_.xplane_ship_index), first<kXPlaneVehxBytes>(d.ship.bytes));
          transmit(d, d.ship, r);
        }
        if (refresh_overrides) {
          for (const Packet& o : d.overrides) transmit(d, o, r);
          if (f.utc_s > 0.0) {
            int day = 0;
            double second = 0.0;
            utc_day_and_second(f.utc_s, day, second);
            set_dref_value(first<kXPlaneDrefBytes>(d.clock[kClockDateDays].bytes), static_cast<float>(day));
            set_dref_value(first<kXPlaneDrefBytes>(d.clock[kClockZuluSec].bytes), static_cast<float>(second));
            for (const Packet& c : d.clock) transmit(d, c, r);
          }
        }
        double az_deg = std::fmod(f.heli.rotor_azimuth_rad * kDegPerRad, 360.0);
        if (az_deg < 0.0) az_deg += 360.0;
        const float values[kDrefCount] = {static_cast<float>(az_deg), static_cast<float>(f.heli.cyclic_longitudinal),
                                          static_cast<float>(f.heli.cyclic_lateral), static_cast<float>(f.heli.pedals)};
        for (std::size_t k = 0; k < kDrefCount; ++k) {
          set_dref_value(first<kXPlaneDrefBytes>(d.drefs[k].bytes), values[k]);
          transmit(d, d.drefs[k], r);
        }
        break;
      }
    }
  }
  ++frames_;
  return r;
}

}  // namespace hsim::hal
