#include "hal/inceptors/evdev_source.hpp"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <libevdev/libevdev.h>
#include <linux/input.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <cstring>
#include <ctime>

#include <fmt/format.h>

namespace hsim::hal {

bool evdev_code_from_name(std::uint16_t type, const std::string& name, std::uint32_t& code) noexcept {
  unsigned v = 0;
  const auto r = std::from_chars(name.data(), name.data() + name.size(), v, 0 == name.rfind("0x", 0) ? 16 : 10);
  if (!name.empty() && r.ec == std::errc{} && r.ptr == name.data() + name.size()) {
    code = v;
    return true;
  }
  if (name.rfind("0x", 0) == 0) {
    const auto r2 = std::from_chars(name.data() + 2, name.data() + name.size(), v, 16);
    if (r2.ec == std::errc{} && r2.ptr == name.data() + name.size()) {
      code = v;
      return true;
    }
  }
  const int c = libevdev_event_code_from_name(type, name.c_str());
  if (c < 0) return false;
  code = static_cast<std::uint32_t>(c);
  return true;
}

std::string evdev_code_name(std::uint16_t type, std::uint32_t code) {
  const char* n = libevdev_event_code_get_name(type, code);
  return n != nullptr ? std::string(n) : std::to_string(code);
}

namespace {
std::vector<std::string> event_nodes(const std::string& dir) {
  std::vector<std::string> nodes;
  if (DIR* d = ::opendir(dir.c_str())) {
    while (dirent* e = ::readdir(d)) {
      if (std::strncmp(e->d_name, "event", 5) == 0) nodes.push_back(dir + "/" + e->d_name);
    }
    ::closedir(d);
  }
  std::sort(nodes.begin(), nodes.end());
  return nodes;
}

bool matches(const DeviceMatch& m, libevdev* dev, const std::string& path) {
  if (!m.path.empty() && m.path != path) return false;
  if (m.vendor != 0 && libevdev_get_id_vendor(dev) != m.vendor) return false;
  if (m.product != 0 && libevdev_get_id_product(dev) != m.product) return false;
  if (!m.serial.empty()) {
    const char* u = libevdev_get_uniq(dev);
    if (u == nullptr || m.serial != u) return false;
  }
  if (!m.name.empty()) {
    const char* n = libevdev_get_name(dev);
    if (n == nullptr || std::strstr(n, m.name.c_str()) == nullptr) return false;
  }
  return true;
}

rt::Nanos event_time(const input_event& ev) noexcept {
  return static_cast<rt::Nanos>(ev.input_event_sec) * rt::kNanosPerSecond +
         static_cast<rt::Nanos>(ev.input_event_usec) * 1000;
}
}  // namespace

std::vector<EvdevNodeInfo> list_evdev_nodes(const std::string& dir) {
  std::vector<EvdevNodeInfo> out;
  for (const std::string& p : event_nodes(dir)) {
    const int fd = ::open(p.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) continue;
    libevdev* dev = nullptr;
    if (libevdev_new_from_fd(fd, &dev) == 0) {
      EvdevNodeInfo i;
      i.path = p;
      i.name = libevdev_get_name(dev) != nullptr ? libevdev_get_name(dev) : "";
      i.uniq = libevdev_get_uniq(dev) != nullptr ? libevdev_get_uniq(dev) : "";
      i.vendor = static_cast<std::uint16_t>(libevdev_get_id_vendor(dev));
      i.product = static_cast<std::uint16_t>(libevdev_get_id_product(dev));
      i.bustype = static_cast<std::uint16_t>(libevdev_get_id_bustype(dev));
      for (unsigned c = 0; c < ABS_CNT; ++c) i.abs_axes += libevdev_has_event_code(dev, EV_ABS, c);
      for (unsigned c = 0; c < KEY_CNT; ++c) i.keys += libevdev_has_event_code(dev, EV_KEY, c);
      out.push_back(i);
      libevdev_free(dev);
    }
    ::close(fd);
  }
  return out;
}

EvdevSource::EvdevSource(const DeviceSpec& spec, std::string dir) : spec_(spec), dir_(std::move(dir)), decoder_(spec) {
  open_matching();
}

EvdevSource::~EvdevSource() { close_device(); }

void EvdevSource::close_device() noexcept {
  if (dev_ != nullptr) {
    if (grabbed_) libevdev_grab(dev_, LIBEVDEV_UNGRAB);
    libevdev_free(dev_);
  }
  dev_ = nullptr;
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  grabbed_ = false;
}

bool EvdevSource::open_matching() {
  for (const std::string& p : event_nodes(dir_)) {
    const int fd = ::open(p.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) continue;
    libevdev* dev = nullptr;
    if (libevdev_new_from_fd(fd, &dev) != 0) {
      ::close(fd);
      continue;
    }
    if (!matches(spec_.match, dev, p)) {
      libevdev_free(dev);
      ::close(fd);
      continue;
    }
    // Event times on CLOCK_MONOTONIC, comparable with the executive's clock.
    int clk = CLOCK_MONOTONIC;
    clock_monotonic_ = ::ioctl(fd, EVIOCSCLOCKID, &clk) == 0;
    if (!clock_monotonic_) libevdev_set_clock_id(dev, CLOCK_MONOTONIC);
    // Full resolution: no kernel-side fuzz filter or flat zone on the bound axes.
    for (const AxisBinding& b : spec_.axes) {
      const input_absinfo* ai = libevdev_get_abs_info(dev, b.input);
      if (ai == nullptr) continue;
      input_absinfo clean = *ai;
      clean.fuzz = 0;
      clean.flat = 0;
      if (ai->fuzz != 0 || ai->flat != 0) libevdev_kernel_set_abs_info(dev, b.input, &clean);
      libevdev_set_abs_fuzz(dev, b.input, 0);
      libevdev_set_abs_flat(dev, b.input, 0);
      decoder_.set_abs_range(static_cast<std::uint16_t>(b.input), ai->minimum, ai->maximum);
    }
    if (spec_.grab) grabbed_ = libevdev_grab(dev, LIBEVDEV_GRAB) == 0;
    dev_ = dev;
    fd_ = fd;
    path_ = p;
    found_ = fmt::format("{} \"{}\" {:04x}:{:04x}{}{}", p, libevdev_get_name(dev), libevdev_get_id_vendor(dev),
                         libevdev_get_id_product(dev),
                         libevdev_get_uniq(dev) != nullptr ? fmt::format(":{}", libevdev_get_uniq(dev)) : "",
                         grabbed_ ? " grabbed" : "");
    seeded_ = false;
    return true;
  }
  return false;
}

bool EvdevSource::reopen() {
  if (fd_ >= 0) return true;
  if (!open_matching()) return false;
  ++counters_.reconnects;
  return true;
}

PollStatus EvdevSource::poll(SourceOutput& out, rt::Nanos now) noexcept {
  if (dev_ == nullptr) return PollStatus::kDisconnected;
  if (!seeded_) {
    // The state at open is the first packet: a stick held still sends nothing.
    for (const AxisBinding& b : spec_.axes) {
      if (libevdev_has_event_code(dev_, EV_ABS, b.input) != 0) {
        decoder_.seed_abs(static_cast<std::uint16_t>(b.input), libevdev_get_event_value(dev_, EV_ABS, b.input), now);
      }
    }
    for (const ButtonBinding& b : spec_.buttons) {
      if (libevdev_has_event_code(dev_, EV_KEY, b.input) != 0) {
        decoder_.seed_key(static_cast<std::uint16_t>(b.input), libevdev_get_event_value(dev_, EV_KEY, b.input) != 0,
                          now);
      }
    }
    decoder_.commit(now, out, counters_);
    out.t_read_ns = now;
    seeded_ = true;
  }
  unsigned flags = LIBEVDEV_READ_FLAG_NORMAL;
  for (int n = 0; n < kMaxEventsPerPoll; ++n) {
    input_event ev{};
    const int rc = libevdev_next_event(dev_, flags, &ev);
    if (rc == -EAGAIN) {
      if (flags == LIBEVDEV_READ_FLAG_SYNC) {
        flags = LIBEVDEV_READ_FLAG_NORMAL;
        continue;
      }
      break;
    }
    if (rc == LIBEVDEV_READ_STATUS_SYNC) {
      if (flags == LIBEVDEV_READ_FLAG_NORMAL) {
        decoder_.begin_resync(out, counters_);  // ev is the SYN_DROPPED itself
        flags = LIBEVDEV_READ_FLAG_SYNC;
        continue;
      }
    } else if (rc != LIBEVDEV_READ_STATUS_SUCCESS) {
      ++counters_.disconnects;
      close_device();
      return PollStatus::kDisconnected;
    }
    EvdevEvent e;
    e.t_ns = clock_monotonic_ ? event_time(ev) : rt::monotonic_now();
    e.type = ev.type;
    e.code = ev.code;
    e.value = ev.value;
    decoder_.handle(e, out, counters_);
    out.t_read_ns = rt::monotonic_now();
  }
  return PollStatus::kOk;
}

std::string EvdevSource::describe() const {
  if (fd_ < 0) return fmt::format("evdev {} not present", spec_.match.describe());
  return fmt::format("evdev {}{}", found_, clock_monotonic_ ? "" : " (EVIOCSCLOCKID refused: read times used)");
}

}  // namespace hsim::hal
