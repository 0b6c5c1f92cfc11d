// `hsim calibrate`: an interactive terminal tool that walks the user through
// every axis of a rig's devices with live bars (full travel -> min/max, the
// positive end -> inversion, release -> centre) and writes the calibrations
// back into the rig file, under each device's identity.
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <limits>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>

#include "commands.hpp"
#include "config/rig_config.hpp"
#include "config/toml_reader.hpp"
#include "hal/inceptors/evdev_source.hpp"
#include "hal/inceptors/hidraw_source.hpp"
#include "hal/inceptors/inceptor_io_thread.hpp"

namespace hsim::app {
namespace {

struct Options {
  std::string rig;
  std::string out;
  bool list = false;
};

class RawTerminal {
 public:
  RawTerminal() {
    if (tcgetattr(STDIN_FILENO, &saved_) != 0) return;
    termios t = saved_;
    t.c_lflag &= ~static_cast<tcflag_t>(ICANON | ECHO);
    t.c_cc[VMIN] = 0;
    t.c_cc[VTIME] = 0;
    ok_ = tcsetattr(STDIN_FILENO, TCSANOW, &t) == 0;
    std::fputs("\x1b[?25l", stdout);  // hide the cursor
  }
  ~RawTerminal() {
    if (ok_) tcsetattr(STDIN_FILENO, TCSANOW, &saved_);
    std::fputs("\x1b[?25h\n", stdout);
    std::fflush(stdout);
  }
  RawTerminal(const RawTerminal&) = delete;
  RawTerminal& operator=(const RawTerminal&) = delete;
  // A key pressed within `ms`, or 0.
  static int key(int ms) {
    pollfd p{STDIN_FILENO, POLLIN, 0};
    if (::poll(&p, 1, ms) <= 0) return 0;
    char c = 0;
    return ::read(STDIN_FILENO, &c, 1) == 1 ? static_cast<unsigned char>(c) : 0;
  }

 private:
  termios saved_{};
  bool ok_ = false;
};

std::string bar(double v, double lo, double hi, int width = 41) {
  std::string s(static_cast<std::size_t>(width), ' ');
  const int zero = lo < 0.0 ? width / 2 : 0;
  const int pos = static_cast<int>(std::lround((std::clamp(v, lo, hi) - lo) / (hi - lo) * (width - 1)));
  for (int i = std::min(zero, pos); i <= std::max(zero, pos); ++i) s[static_cast<std::size_t>(i)] = '=';
  s[static_cast<std::size_t>(zero)] = '|';
  s[static_cast<std::size_t>(pos)] = '#';
  return "[" + s + "]";
}

const char* positive_end(hal::Axis a) {
  switch (a) {
    case hal::Axis::kCyclicX: return "fully FORWARD";
    case hal::Axis::kCyclicY: return "fully RIGHT";
    case hal::Axis::kCollective: return "fully UP";
    case hal::Axis::kPedals: return "RIGHT pedal fully forward";
  }
  return "?";
}

void list_nodes() {
  std::cout << "evdev devices (kind = \"evdev\"):\n";
  for (const auto& n : hal::list_evdev_nodes()) {
    std::cout << fmt::format(
        "  {}  vendor = \"{:04x}\" product = \"{:04x}\" serial = \"{}\"  \"{}\"  {} axes, {} keys\n", n.path, n.vendor,
        n.product, n.uniq, n.name, n.abs_axes, n.keys);
  }
  std::cout << "hidraw devices (kind = \"hidraw\"):\n";
  for (const auto& n : hal::list_hidraw_nodes()) {
    std::cout << fmt::format("  {}  vendor = \"{:04x}\" product = \"{:04x}\" serial = \"{}\"  \"{}\"\n", n.path,
                             n.vendor, n.product, n.uniq, n.name);
  }
}

bool calibratable(hal::DeviceKind k) {
  return k == hal::DeviceKind::kEvdev || k == hal::DeviceKind::kHidraw || k == hal::DeviceKind::kCan ||
         k == hal::DeviceKind::kUdp;
}

int run_calibrate(const Options& o) {
  if (o.list) {
    list_nodes();
    return 0;
  }
  if (o.rig.empty()) {
    std::cerr << "hsim calibrate: --rig FILE is required (a rig file naming your devices and their axes; see "
                 "config/rig/README.md and `hsim calibrate --list`)\n";
    return 2;
  }
  if (isatty(STDIN_FILENO) == 0 || isatty(STDOUT_FILENO) == 0) {
    std::cerr << "hsim calibrate: needs an interactive terminal\n";
    return 2;
  }
  hal::RigSpec rig = config::load_rig(o.rig);
  const std::string out_path = o.out.empty() ? o.rig : o.out;
  bool any = false;
  RawTerminal term;
  for (std::size_t di = 0; di < rig.devices.size(); ++di) {
    hal::DeviceSpec& dev = rig.devices[di];
    if (!calibratable(dev.kind) || dev.axes.empty()) continue;
    // Read raw values: calibration does not matter for `raw`, but a fresh
    // device-range calibration keeps the live bar meaningful from the start.
    std::unique_ptr<hal::InceptorSource> src = hal::make_source(dev);
    for (std::size_t ai = 0; ai < dev.axes.size(); ++ai) {
      hal::AxisBinding& b = dev.axes[ai];
      const bool centred = b.axis != hal::Axis::kCollective;
      const int steps = centred ? 3 : 2;
      double lo = std::numeric_limits<double>::infinity();
      double hi = -std::numeric_limits<double>::infinity();
      double raw = std::numeric_limits<double>::quiet_NaN();
      double at_positive = 0.0;
      bool have = false;
      int step = 0;
      bool skip = false;
      while (step < steps && !skip) {
        hal::SourceOutput out;
        if (!src->connected()) src->reopen();
        src->poll(out, rt::monotonic_now());
        const auto& v = out.axes[static_cast<std::size_t>(b.axis)];
        if (v.fresh) {
          raw = v.raw;
          have = true;
          if (step == 0) {
            lo = std::min(lo, raw);
            hi = std::max(hi, raw);
          }
        }
        hal::Calibration preview = b.cal;
        if (hi > lo) {
          preview.from_device = false;
          preview.min = lo;
          preview.max = hi;
          preview.centre = 0.5 * (lo + hi);
        }
        const double norm = have ? preview.apply(raw) : 0.0;
        std::string prompt;
        if (step == 0) prompt = "move it through its WHOLE travel, several times, then press Enter";
        if (step == 1) prompt = fmt::format("hold it {} and press Enter", positive_end(b.axis));
        if (step == 2) prompt = "let it go to its CENTRE (neutral) and press Enter";
        std::printf("\x1b[H\x1b[2J");
        std::printf("hsim calibrate: %s -> %s\n\n", o.rig.c_str(), out_path.c_str());
        std::printf("device %zu/%zu  %s  (%s)\n", di + 1, rig.devices.size(), dev.name.c_str(),
                    src->describe().c_str());
        std::printf("axis   %zu/%zu  %s  (input %s)   step %d/%d\n\n", ai + 1, dev.axes.size(),
                    std::string(hal::axis_name(b.axis)).c_str(), b.input_name.c_str(), step + 1, steps);
        std::printf("  >> %s\n\n", prompt.c_str());
        if (have) {
          std::printf("  raw  %12.4f   seen min %12.4f  max %12.4f\n", raw, lo, hi);
        } else {
          std::printf("  raw  (no input yet: is the device connected? %s)\n", src->connected() ? "yes" : "no");
        }
        std::printf("  now  %+8.3f  %s\n", norm, bar(norm, centred ? -1.0 : 0.0, 1.0).c_str());
        std::printf("\n  Enter: next step   s: skip this axis (keep its calibration)   q: quit without saving\n");
        std::fflush(stdout);
        const int k = RawTerminal::key(30);
        if (k == 'q') {
          std::printf("\nquit: nothing written\n");
          return 1;
        }
        if (k == 's') skip = true;
        if (k == '\n' || k == '\r') {
          if (step == 0 && !(hi > lo)) continue;  // nothing moved yet
          if (step == 1) at_positive = raw;
          if (step == 2) b.cal.centre = raw;
          ++step;
        }
      }
      if (skip) continue;
      b.cal.from_device = false;
      b.cal.centred = centred;
      b.cal.min = lo;
      b.cal.max = hi;
      // The positive end nearer the low raw end means the axis runs backwards.
      b.cal.invert = std::fabs(at_positive - lo) < std::fabs(at_positive - hi);
      if (!centred) {
        b.cal.centre = 0.5 * (lo + hi);
      } else if (!(b.cal.centre > lo && b.cal.centre < hi)) {
        b.cal.centre = 0.5 * (lo + hi);  // a centre at an end stop would make the axis one-sided
      }
      any = true;
    }
  }
  std::printf("\x1b[H\x1b[2J");
  if (!any) {
    std::printf("hsim calibrate: no axis calibrated; nothing written\n");
    return 1;
  }
  std::printf("hsim calibrate: results\n\n");
  for (const auto& d : rig.devices) {
    for (const auto& b : d.axes) {
      if (b.cal.from_device || !calibratable(d.kind)) continue;
      const std::string centre = b.cal.centred ? fmt::format("{:10.4f}", b.cal.centre) : fmt::format("{:>10}", "-");
      std::printf("  %-12s %-11s min %10.4f  centre %s  max %10.4f  %s\n", d.name.c_str(),
                  std::string(hal::axis_name(b.axis)).c_str(), b.cal.min, centre.c_str(), b.cal.max,
                  b.cal.invert ? "inverted" : "");
    }
  }
  std::printf("\nwrite %s? (y/n) ", out_path.c_str());
  std::fflush(stdout);
  int k = 0;
  while (k != 'y' && k != 'n' && k != 'q') k = RawTerminal::key(1000);
  if (k != 'y') {
    std::printf("\nnothing written\n");
    return 1;
  }
  const std::string text = config::write_rig(rig);
  config::load_rig_from_string(text, out_path);  // what we write must read back
  std::ofstream(out_path) << text;
  std::printf("\nwrote %s\n", out_path.c_str());
  return 0;
}

void add_calibrate(CLI::App& app) {
  static Options o;
  auto* cmd = app.add_subcommand("calibrate", "Calibrate the rig's inceptor axes interactively and write the rig file");
  cmd->add_option("--rig", o.rig, "Rig file (config/rig/*.toml) naming the devices and axes");
  cmd->add_option("--out", o.out, "Write here instead of back into the rig file");
  cmd->add_flag("--list", o.list, "List the evdev and hidraw devices of this machine with their identities");
  cmd->callback([] {
    try {
      exit_code() = run_calibrate(o);
    } catch (const std::exception& e) {
      std::cerr << "hsim calibrate: " << e.what() << "\n";
      exit_code() = 2;
    }
  });
}

const Registrar kRegister{"calibrate", 60, &add_calibrate};
}  // namespace

}  // namespace hsim::app
