#include "hal/inceptors/hidraw_source.hpp"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <linux/hidraw.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>

#include <fmt/format.h>

namespace hsim::hal {

namespace {
std::vector<std::string> hidraw_nodes(const std::string& dir) {
  std::vector<std::string> nodes;
  if (DIR* d = ::opendir(dir.c_str())) {
    while (dirent* e = ::readdir(d)) {
      if (std::strncmp(e->d_name, "hidraw", 6) == 0) nodes.push_back(dir + "/" + e->d_name);
    }
    ::closedir(d);
  }
  std::sort(nodes.begin(), nodes.end());
  return nodes;
}

bool node_info(int fd, HidrawNodeInfo& i) {
  hidraw_devinfo info{};
  if (::ioctl(fd, HIDIOCGRAWINFO, &info) != 0) return false;
  i.vendor = static_cast<std::uint16_t>(info.vendor);
  i.product = static_cast<std::uint16_t>(info.product);
  i.bustype = info.bustype;
  char buf[256] = {};
  if (::ioctl(fd, HIDIOCGRAWNAME(sizeof buf - 1), buf) >= 0) i.name = buf;
#ifdef HIDIOCGRAWUNIQ
  std::memset(buf, 0, sizeof buf);
  if (::ioctl(fd, HIDIOCGRAWUNIQ(sizeof buf - 1), buf) >= 0) i.uniq = buf;
#endif
  return true;
}
}  // namespace

std::vector<HidrawNodeInfo> list_hidraw_nodes(const std::string& dir) {
  std::vector<HidrawNodeInfo> out;
  for (const std::string& p : hidraw_nodes(dir)) {
    const int fd = ::open(p.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) continue;
    HidrawNodeInfo i;
    i.path = p;
    if (node_info(fd, i)) out.push_back(i);
    ::close(fd);
  }
  return out;
}

bool HidReportMapper::bind(const DeviceSpec& spec, const HidReportDescriptor& d, std::string& error) {
  spec_ = spec;
  desc_ = d;
  layout_ = false;
  axes_.clear();
  buttons_.clear();
  for (std::size_t i = 0; i < spec_.axes.size(); ++i) {
    AxisBinding& b = spec_.axes[i];
    const int f = d.find_usage(b.input >> 16, b.input & 0xFFFF);
    if (f < 0) {
      error =
          fmt::format("{}: the device has no usage 0x{:02x}:0x{:02x}", b.input_name, b.input >> 16, b.input & 0xFFFF);
      return false;
    }
    const HidField& field = d.fields[static_cast<std::size_t>(f)];
    if (b.cal.from_device) b.cal.take_device_range(field.logical_min, field.logical_max);
    axes_.push_back({i, field});
  }
  for (std::size_t i = 0; i < spec_.buttons.size(); ++i) {
    const HidButtonRef r = hid_find_button(d, spec_.buttons[i].input);
    if (r.field < 0) {
      error = fmt::format("{}: the device has no button {} (it has {})", spec_.buttons[i].input_name,
                          spec_.buttons[i].input, d.button_count());
      return false;
    }
    buttons_.push_back({i, r, {}});
  }
  return true;
}

bool HidReportMapper::bind_layout(const DeviceSpec& spec, std::string& error) {
  spec_ = spec;
  desc_ = HidReportDescriptor{};
  layout_ = true;
  axes_.clear();
  buttons_.clear();
  auto field_of = [&](std::uint32_t index, HidField& f) {
    if (index >= spec_.hid_layout.size()) return false;
    const HidLayoutField& l = spec_.hid_layout[index];
    f.report_id = l.report_id;
    f.bit_offset = l.bit_offset;
    f.bit_size = l.bit_size;
    f.logical_min = l.is_signed ? std::min(l.logical_min, -1) : l.logical_min;
    f.logical_max = l.logical_max;
    return true;
  };
  for (const HidLayoutField& l : spec_.hid_layout) {
    if (l.report_id != 0) desc_.uses_report_ids = true;
  }
  for (std::size_t i = 0; i < spec_.axes.size(); ++i) {
    HidField f;
    if (!field_of(spec_.axes[i].input, f)) {
      error = fmt::format("{}: no layout field {}", spec_.axes[i].input_name, spec_.axes[i].input);
      return false;
    }
    if (spec_.axes[i].cal.from_device) {
      spec_.axes[i].cal.take_device_range(spec_.hid_layout[spec_.axes[i].input].logical_min,
                                          spec_.hid_layout[spec_.axes[i].input].logical_max);
    }
    axes_.push_back({i, f});
  }
  for (std::size_t i = 0; i < spec_.buttons.size(); ++i) {
    HidField f;
    if (!field_of(spec_.buttons[i].input, f)) {
      error = fmt::format("{}: no layout field {}", spec_.buttons[i].input_name, spec_.buttons[i].input);
      return false;
    }
    buttons_.push_back({i, {}, f});
  }
  return true;
}

void HidReportMapper::handle(const std::uint8_t* report, std::size_t len, rt::Nanos t, SourceOutput& out,
                             SourceCounters& c) noexcept {
  ++c.frames;
  if (report == nullptr || len == 0) {
    ++c.rejected_length;
    return;
  }
  const std::uint8_t id = desc_.uses_report_ids ? report[0] : 0;
  if (!layout_) {
    const std::size_t want = desc_.report_bytes(id);
    if (want == 0) {
      ++c.rejected_type;  // a report id the descriptor does not declare
      return;
    }
    if (len != want) {
      ++c.rejected_length;
      return;
    }
  } else if (spec_.hid_report_bytes != 0 && len != spec_.hid_report_bytes) {
    ++c.rejected_length;
    return;
  }
  // Validate everything first, so a bad report changes nothing.
  std::array<double, 16> values{};
  std::size_t used = 0;
  bool any = false;
  for (const AxisRef& a : axes_) {
    if (a.field.report_id != id) continue;
    std::int32_t v = 0;
    if (!hid_field_value(desc_, a.field, 0, report, len, v)) {
      ++c.rejected_length;
      return;
    }
    if (v < a.field.logical_min || v > a.field.logical_max) {
      ++c.rejected_range;  // HID 1.11 5.8: out of the logical range = no meaningful data
      return;
    }
    if (used < values.size()) values[used++] = v;
  }
  used = 0;
  for (const AxisRef& a : axes_) {
    if (a.field.report_id != id) continue;
    const AxisBinding& b = spec_.axes[a.binding];
    if (used < values.size()) {
      out.set_axis(b.axis, b.cal.apply(values[used]), t, values[used]);
      ++used;
    }
    any = true;
  }
  for (const ButtonRef& b : buttons_) {
    bool pressed = false;
    if (layout_) {
      if (b.layout.report_id != id) continue;
      std::int32_t v = 0;
      if (!hid_field_value(desc_, b.layout, 0, report, len, v)) continue;
      pressed = v != 0;
    } else {
      if (desc_.fields[static_cast<std::size_t>(b.ref.field)].report_id != id) continue;
      if (!hid_button_pressed(desc_, b.ref, report, len, pressed)) continue;
    }
    const ButtonBinding& bb = spec_.buttons[b.binding];
    out.set_button(bb.button, pressed != bb.invert, t);
    any = true;
  }
  if (any) {
    ++c.accepted;
  } else {
    ++c.unmapped;
  }
}

HidrawSource::HidrawSource(const DeviceSpec& spec, std::string dir) : spec_(spec), dir_(std::move(dir)) {
  open_matching();
}

HidrawSource::~HidrawSource() {
  if (fd_ >= 0) ::close(fd_);
}

bool HidrawSource::open_matching() {
  const DeviceMatch& m = spec_.match;
  for (const std::string& p : hidraw_nodes(dir_)) {
    if (!m.path.empty() && m.path != p) continue;
    const int fd = ::open(p.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) continue;
    HidrawNodeInfo i;
    i.path = p;
    if (!node_info(fd, i) || (m.vendor != 0 && i.vendor != m.vendor) || (m.product != 0 && i.product != m.product) ||
        (!m.serial.empty() && i.uniq != m.serial) || (!m.name.empty() && i.name.find(m.name) == std::string::npos)) {
      ::close(fd);
      continue;
    }
    std::string err;
    bool ok = false;
    if (spec_.hid_use_layout) {
      ok = mapper_.bind_layout(spec_, err);
    } else {
      int size = 0;
      hidraw_report_descriptor rd{};
      if (::ioctl(fd, HIDIOCGRDESCSIZE, &size) == 0 && size > 0 && size <= HID_MAX_DESCRIPTOR_SIZE) {
        rd.size = static_cast<std::uint32_t>(size);
        if (::ioctl(fd, HIDIOCGRDESC, &rd) == 0) {
          HidReportDescriptor d;
          ok = parse_hid_descriptor(rd.value, rd.size, d, err) && mapper_.bind(spec_, d, err);
        } else {
          err = fmt::format("HIDIOCGRDESC: {}", std::strerror(errno));
        }
      } else {
        err = "no report descriptor";
      }
      if (!ok && !spec_.hid_layout.empty()) ok = mapper_.bind_layout(spec_, err);
    }
    if (!ok) {
      error_ = fmt::format("{}: {}", p, err);
      ::close(fd);
      continue;
    }
    fd_ = fd;
    found_ =
        fmt::format("{} \"{}\" {:04x}:{:04x}{}", p, i.name, i.vendor, i.product, i.uniq.empty() ? "" : ":" + i.uniq);
    return true;
  }
  return false;
}

bool HidrawSource::reopen() {
  if (fd_ >= 0) return true;
  if (!open_matching()) return false;
  ++counters_.reconnects;
  return true;
}

PollStatus HidrawSource::poll(SourceOutput& out, rt::Nanos) noexcept {
  if (fd_ < 0) return PollStatus::kDisconnected;
  for (int n = 0; n < 256; ++n) {
    std::uint8_t buf[kHidMaxReportBits / 8 + 1];
    const ssize_t got = ::read(fd_, buf, sizeof buf);
    if (got < 0) {
      if (errno == EAGAIN || errno == EWOULDBLOCK) break;
      if (errno == EINTR) continue;
      // The device went away (hidraw returns EIO after disconnect, ENODEV on some paths).
      ++counters_.disconnects;
      ::close(fd_);
      fd_ = -1;
      return PollStatus::kDisconnected;
    }
    if (got == 0) break;
    const rt::Nanos t = rt::monotonic_now();
    ++counters_.no_timestamp;
    mapper_.handle(buf, static_cast<std::size_t>(got), t, out, counters_);
    out.t_read_ns = t;
  }
  return PollStatus::kOk;
}

std::string HidrawSource::describe() const {
  if (fd_ < 0)
    return fmt::format("hidraw {} not present{}", spec_.match.describe(), error_.empty() ? "" : ": " + error_);
  return fmt::format("hidraw {} ({} input fields, {} buttons)", found_, mapper_.descriptor().fields.size(),
                     mapper_.descriptor().button_count());
}

}  // namespace hsim::hal
