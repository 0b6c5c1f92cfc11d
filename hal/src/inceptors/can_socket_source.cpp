#include "hal/inceptors/can_socket_source.hpp"

#include <errno.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <linux/errqueue.h>
#include <linux/net_tstamp.h>
#include <net/if.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstring>
#include <vector>

#include <fmt/format.h>

#include "hal/inceptors/inceptor_clock.hpp"

namespace hsim::hal {

CanSocketSource::CanSocketSource(const DeviceSpec& spec) : spec_(spec), decoder_(spec) { open_socket(); }

CanSocketSource::~CanSocketSource() { close_socket(); }

void CanSocketSource::close_socket() noexcept {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

bool CanSocketSource::open_socket() {
  const unsigned ifindex = if_nametoindex(spec_.interface.c_str());
  if (ifindex == 0) {
    error_ = fmt::format("no interface {}", spec_.interface);
    return false;
  }
  const int s = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (s < 0) {
    error_ = fmt::format("socket(PF_CAN): {}", std::strerror(errno));
    return false;
  }
  std::vector<can_filter> filters;
  for (const auto& [id, ext] : decoder_.identifiers()) {
    can_filter f{};
    f.can_id = ext ? (id | CAN_EFF_FLAG) : id;
    f.can_mask = (ext ? CAN_EFF_MASK : CAN_SFF_MASK) | CAN_EFF_FLAG | CAN_RTR_FLAG;
    filters.push_back(f);
  }
  if (::setsockopt(s, SOL_CAN_RAW, CAN_RAW_FILTER, filters.empty() ? nullptr : filters.data(),
                   static_cast<socklen_t>(filters.size() * sizeof(can_filter))) != 0) {
    error_ = fmt::format("CAN_RAW_FILTER: {}", std::strerror(errno));
    ::close(s);
    return false;
  }
  const can_err_mask_t err_mask = CAN_ERR_TX_TIMEOUT | CAN_ERR_LOSTARB | CAN_ERR_CRTL | CAN_ERR_PROT | CAN_ERR_TRX |
                                  CAN_ERR_ACK | CAN_ERR_BUSOFF | CAN_ERR_BUSERROR | CAN_ERR_RESTARTED;
  ::setsockopt(s, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof err_mask);
  const int on = 1;
  if (spec_.can_fd) ::setsockopt(s, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &on, sizeof on);
  const int ts_flags = SOF_TIMESTAMPING_RX_SOFTWARE | SOF_TIMESTAMPING_SOFTWARE;
  timestamping_ = ::setsockopt(s, SOL_SOCKET, SO_TIMESTAMPING, &ts_flags, sizeof ts_flags) == 0;
  if (!timestamping_) ::setsockopt(s, SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof on);
  ::setsockopt(s, SOL_SOCKET, SO_RXQ_OVFL, &on, sizeof on);
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = static_cast<int>(ifindex);
  if (::bind(s, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
    error_ = fmt::format("bind {}: {}", spec_.interface, std::strerror(errno));
    ::close(s);
    return false;
  }
  fd_ = s;
  last_drops_ = 0;
  error_.clear();
  return true;
}

bool CanSocketSource::reopen() {
  if (fd_ >= 0) return true;
  if (!open_socket()) return false;
  ++counters_.reconnects;
  return true;
}

PollStatus CanSocketSource::poll(SourceOutput& out, rt::Nanos) noexcept {
  if (fd_ < 0) return PollStatus::kDisconnected;
  const rt::Nanos offset = realtime_minus_monotonic_ns();
  for (int n = 0; n < kMaxFramesPerPoll; ++n) {
    canfd_frame raw{};
    alignas(cmsghdr) char control[256];
    iovec iov{&raw, sizeof raw};
    msghdr msg{};
    msg.msg_iov = &iov;
    msg.msg_iovlen = 1;
    msg.msg_control = control;
    msg.msg_controllen = sizeof control;
    const ssize_t got = ::recvmsg(fd_, &msg, MSG_DONTWAIT);
    if (got < 0) {
      if (errno == EAGAIN || errno == EWOULDBLOCK) break;
      if (errno == EINTR) continue;
      if (errno == ENODEV || errno == ENETDOWN || errno == ENXIO) {
        ++counters_.disconnects;
        error_ = fmt::format("{}: {}", spec_.interface, std::strerror(errno));
        close_socket();
        return PollStatus::kDisconnected;
      }
      ++counters_.read_errors;
      return PollStatus::kError;
    }
    const rt::Nanos t_read = rt::monotonic_now();
    CanFrame f;
    if (got == CAN_MTU) {
      f.fd = false;
      if (raw.len > CAN_MAX_DLEN) {
        ++counters_.frames;
        ++counters_.rejected_length;
        continue;
      }
    } else if (got == CANFD_MTU) {
      f.fd = true;
      f.fd_flags = raw.flags;
      if (raw.len > CANFD_MAX_DLEN) {
        ++counters_.frames;
        ++counters_.rejected_length;
        continue;
      }
    } else {
      ++counters_.frames;
      ++counters_.rejected_length;
      continue;
    }
    f.error = (raw.can_id & CAN_ERR_FLAG) != 0;
    f.rtr = (raw.can_id & CAN_RTR_FLAG) != 0;
    f.extended = (raw.can_id & CAN_EFF_FLAG) != 0;
    f.id = f.error ? (raw.can_id & CAN_ERR_MASK) : (f.extended ? raw.can_id & CAN_EFF_MASK : raw.can_id & CAN_SFF_MASK);
    f.len = raw.len;
    std::memcpy(f.data.data(), raw.data, raw.len);
    for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
      if (c->cmsg_level != SOL_SOCKET) continue;
      if (c->cmsg_type == SCM_TIMESTAMPING) {
        scm_timestamping tss{};
        std::memcpy(&tss, CMSG_DATA(c), sizeof tss);
        if (tss.ts[0].tv_sec != 0 || tss.ts[0].tv_nsec != 0) f.t_kernel_ns = realtime_to_monotonic(tss.ts[0], offset);
      } else if (c->cmsg_type == SCM_TIMESTAMPNS) {
        timespec ts{};
        std::memcpy(&ts, CMSG_DATA(c), sizeof ts);
        f.t_kernel_ns = realtime_to_monotonic(ts, offset);
      } else if (c->cmsg_type == SO_RXQ_OVFL) {
        std::uint32_t drops = 0;
        std::memcpy(&drops, CMSG_DATA(c), sizeof drops);
        if (drops > last_drops_) counters_.kernel_drops += drops - last_drops_;
        last_drops_ = drops;
      }
    }
    if (f.t_kernel_ns == 0) {
      ++counters_.no_timestamp;
      f.t_kernel_ns = t_read;
    }
    const std::uint64_t rejected_before = counters_.rejected();
    decoder_.handle(f, out, counters_);
    if (counters_.rejected() != rejected_before) out.flags |= kStatusRejecting;
    out.t_read_ns = t_read;
  }
  return PollStatus::kOk;
}

std::string CanSocketSource::describe() const {
  if (fd_ < 0) return fmt::format("can {} closed: {}", spec_.interface, error_);
  return fmt::format("can {} ({}, {} identifiers, {}{})", spec_.interface,
                     spec_.protocol == CanProtocol::kCanAerospace ? "CANaerospace" : "generic",
                     decoder_.identifiers().size(), timestamping_ ? "SO_TIMESTAMPING" : "SO_TIMESTAMPNS",
                     spec_.match.can_node >= 0 ? fmt::format(", node {}", spec_.match.can_node) : "");
}

}  // namespace hsim::hal
