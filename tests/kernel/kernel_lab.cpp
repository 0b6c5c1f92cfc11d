// Kernel lab: runs inside Debian's kernel under qemu (run-lab.sh), on a real
// vcan0 and a real uhid joystick, through the same hal sources and I/O
// thread as the cockpit. Statically linked; prints "LAB <name> <value>"
// lines that run-lab.sh collects into the report.
#include <gtest/gtest.h>

#include <errno.h>
#include <fcntl.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <linux/input.h>
#include <sys/ioctl.h>
#include <linux/uhid.h>
#include <net/if.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <thread>

#include "hal/inceptors/can_socket_source.hpp"
#include "hal/inceptors/evdev_source.hpp"
#include "hal/inceptors/hidraw_source.hpp"
#include "hal/inceptors/inceptor_age.hpp"
#include "hal/inceptors/inceptor_io_thread.hpp"
#include "../hal/hid_test_descriptors.hpp"

namespace hsim::hal {
namespace {

constexpr rt::Nanos kMs = 1'000'000;
constexpr rt::Nanos kDynamicsPeriod = 2'600'000;
// As on a cockpit PC: the inceptor I/O thread runs SCHED_FIFO (the lab VM runs as root).
const IoThreadOptions kLabIo{60, -1};

void lab(const char* name, double value, const char* unit) { std::printf("LAB %s %.3f %s\n", name, value, unit); }

// ---------------------------------------------------------------- CAN
int can_tx() {
  const int s = ::socket(PF_CAN, SOCK_RAW, CAN_RAW);
  sockaddr_can a{};
  a.can_family = AF_CAN;
  a.can_ifindex = static_cast<int>(if_nametoindex("vcan0"));
  ::bind(s, reinterpret_cast<sockaddr*>(&a), sizeof a);
  return s;
}

void send(int s, const CanFrame& f) {
  can_frame raw{};
  raw.can_id = f.error ? (f.id | CAN_ERR_FLAG) : (f.extended ? (f.id | CAN_EFF_FLAG) : f.id);
  raw.len = f.len;
  std::memcpy(raw.data, f.data.data(), f.len);
  ASSERT_EQ(::write(s, &raw, sizeof raw), static_cast<ssize_t>(sizeof raw)) << std::strerror(errno);
}

template <typename Pred>
bool wait_for(const InceptorIoThread& io, Pred p, int ms = 2000) {
  for (int i = 0; i < ms; ++i) {
    InceptorSample s;
    if (io.latest().read(s) != 0 && p(s)) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return false;
}

RigSpec can_rig() {
  RigSpec rig;
  DeviceSpec cas;
  cas.name = "canaerospace";
  cas.kind = DeviceKind::kCan;
  cas.interface = "vcan0";
  cas.match.can_node = 5;
  cas.period_ms = 10.0;
  add_default_bindings(cas);
  cas.axes.pop_back();  // collective comes from the generic PDO below
  rig.devices.push_back(cas);
  DeviceSpec pdo;
  pdo.name = "canopen-collective";
  pdo.kind = DeviceKind::kCan;
  pdo.interface = "vcan0";
  pdo.protocol = CanProtocol::kGeneric;
  pdo.period_ms = 10.0;
  CanSignal lever;
  lever.name = "lever";
  lever.can_id = 0x181;  // TPDO1 of CANopen node 1
  lever.width_bits = 16;
  lever.valid_max = 4095;
  pdo.signals.push_back(lever);
  CanSignal beep;
  beep.name = "beep";
  beep.can_id = 0x181;
  beep.byte_offset = 2;
  beep.width_bits = 1;
  pdo.signals.push_back(beep);
  AxisBinding coll;
  coll.axis = Axis::kCollective;
  coll.input = 0;
  coll.cal.from_device = false;
  coll.cal.centred = false;
  coll.cal.min = 0;
  coll.cal.max = 4000;
  pdo.axes.push_back(coll);
  ButtonBinding b;
  b.button = Button::kCollectiveBeepUp;
  b.input = 1;
  pdo.buttons.push_back(b);
  rig.devices.push_back(pdo);
  return rig;
}

std::unique_ptr<InceptorIoThread> start_can(const RigSpec& rig) {
  std::vector<std::unique_ptr<InceptorSource>> src;
  for (const auto& d : rig.devices) src.push_back(make_source(d));
  auto io = std::make_unique<InceptorIoThread>(rig, std::move(src), kLabIo);
  EXPECT_EQ(io->start(), "");
  return io;
}

TEST(CanLab, CanAerospaceAndGenericFramesDecodeToTheExpectedSample) {
  const RigSpec rig = can_rig();
  auto io = start_can(rig);
  ASSERT_TRUE(io->source(0).connected()) << io->source(0).describe();
  std::printf("%s\n%s\n", io->source(0).describe().c_str(), io->source(1).describe().c_str());
  const int tx = can_tx();
  const rt::Nanos t_send = rt::monotonic_now();
  send(tx, make_canaerospace_float(400, 5, 1, 0.5f));       // pitch aft 0.5 -> cyclic_x -0.5
  send(tx, make_canaerospace_float(401, 5, 1, -0.25f));     // roll
  send(tx, make_canaerospace_short2(403, 5, 1, 16384, 0));  // yaw SHORT2
  CanFrame pdo;
  pdo.len = 3;
  CanSignal lever = rig.devices[1].signals[0];
  encode_signal_raw(lever, 3000, pdo);
  pdo.data[2] = 1;
  send(tx, pdo);
  ASSERT_TRUE(wait_for(*io, [](const InceptorSample& s) {
    return s.axis(Axis::kCyclicX).updates > 0 && s.axis(Axis::kCyclicY).updates > 0 &&
           s.axis(Axis::kPedals).updates > 0 && s.axis(Axis::kCollective).updates > 0;
  }));
  InceptorSample s;
  io->latest().read(s);
  EXPECT_FLOAT_EQ(s.axis(Axis::kCyclicX).value, -0.5f);
  EXPECT_FLOAT_EQ(s.axis(Axis::kCyclicY).value, -0.25f);
  EXPECT_NEAR(s.axis(Axis::kPedals).value, 16384.0 / 32767.0, 1e-6);
  EXPECT_FLOAT_EQ(s.axis(Axis::kCollective).value, 0.75f);
  EXPECT_TRUE(s.pressed(Button::kCollectiveBeepUp));
  // Kernel receive times on CLOCK_MONOTONIC: after the send, before the read.
  for (std::size_t a = 0; a < kAxisCount; ++a) {
    EXPECT_GE(s.axes[a].t_kernel_ns, t_send);
    EXPECT_LE(s.axes[a].t_kernel_ns, s.t_read_ns);
  }
  lab("can_receive_to_read_us", static_cast<double>(s.t_read_ns - s.t_kernel_ns) / 1e3, "us");
  // A foreign node and a wrong data type are rejected and counted.
  send(tx, make_canaerospace_float(401, 9, 2, 0.9f));
  CanFrame bad = make_canaerospace_float(401, 5, 3, 0.9f);
  bad.data[1] = 3;
  send(tx, bad);
  send(tx, make_canaerospace_float(401, 5, 9, 0.1f));  // codes 2..8 missing
  ASSERT_TRUE(
      wait_for(*io, [](const InceptorSample& x) { return std::fabs(x.axis(Axis::kCyclicY).value - 0.1f) < 1e-6f; }));
  InceptorCounters c;
  io->counters().read(c);
  EXPECT_EQ(c.devices[0].rejected_peer, 1U);
  EXPECT_EQ(c.devices[0].rejected_type, 1U);
  EXPECT_EQ(c.devices[0].sequence_gaps, 7U);
  EXPECT_EQ(c.devices[0].no_timestamp, 0U);
  ::close(tx);
}

TEST(CanLab, TimestampsAreMonotonicAndInputAgeIsBounded) {
  const RigSpec rig = can_rig();
  auto io = start_can(rig);
  const int tx = can_tx();
  // A 100 Hz CANaerospace roll sender and a 2.6 ms "dynamics" reader.
  std::atomic<bool> done{false};
  std::thread sender([&] {
    rt::Nanos t = rt::monotonic_now();
    for (int i = 0; i < 200 && !done; ++i) {
      send(tx, make_canaerospace_float(401, 5, static_cast<std::uint8_t>(i), static_cast<float>(i % 100) / 100.0f));
      t += 10 * kMs;
      rt::sleep_until(t);
    }
  });
  InputAgeStats age;
  rt::Nanos last_kernel = 0;
  int backwards = 0;
  rt::Nanos t = rt::monotonic_now();
  for (int k = 0; k < 700; ++k) {
    t += kDynamicsPeriod;
    rt::sleep_until(t);
    InceptorSample s;
    if (io->latest().read(s) == 0 || s.axis(Axis::kCyclicY).updates == 0) continue;
    if (s.axis(Axis::kCyclicY).t_kernel_ns < last_kernel) ++backwards;
    last_kernel = s.axis(Axis::kCyclicY).t_kernel_ns;
    age.add(rt::monotonic_now() - s.axis(Axis::kCyclicY).t_kernel_ns);
  }
  done = true;
  sender.join();
  EXPECT_EQ(backwards, 0);
  ASSERT_GT(age.count(), 500U);
  lab("can_input_age_p50_ms", static_cast<double>(age.quantile_ns(0.5)) / 1e6, "ms");
  lab("can_input_age_p99_ms", static_cast<double>(age.quantile_ns(0.99)) / 1e6, "ms");
  lab("can_input_age_max_ms", static_cast<double>(age.max_ns()) / 1e6, "ms");
  // Acceptance figure: p99 at most one dynamics period plus the device's
  // period. Reported, not asserted: under qemu's TCG emulation on a shared
  // host the guest's scheduling noise dominates (tests/kernel/README.md).
  lab("can_input_age_p99_within_bound", age.quantile_ns(0.99) <= kDynamicsPeriod + 10 * kMs ? 1.0 : 0.0, "bool");
  ::close(tx);
}

TEST(CanLab, FdFramesCarryGenericSignals) {
  // vcan0 has MTU 72 (run-lab.sh), so CAN FD frames pass.
  RigSpec rig;
  DeviceSpec d;
  d.name = "fd-grip";
  d.kind = DeviceKind::kCan;
  d.interface = "vcan0";
  d.protocol = CanProtocol::kGeneric;
  CanSignal s;
  s.name = "twist";
  s.can_id = 0x2A0;
  s.byte_offset = 10;  // beyond the 8 bytes of a classic frame
  s.width_bits = 16;
  s.is_signed = true;
  s.big_endian = true;
  s.scale = 1.0 / 32767.0;
  d.signals.push_back(s);
  AxisBinding a;
  a.axis = Axis::kPedals;
  a.input = 0;
  a.cal.from_device = false;
  d.axes.push_back(a);
  rig.devices.push_back(d);
  auto io = start_can(rig);
  const int tx = can_tx();
  const int on = 1;
  ASSERT_EQ(::setsockopt(tx, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &on, sizeof on), 0);
  canfd_frame f{};
  f.can_id = 0x2A0;
  f.len = 12;
  f.flags = CANFD_BRS;
  f.data[10] = 0xC0;  // -16384 big-endian
  f.data[11] = 0x00;
  ASSERT_EQ(::write(tx, &f, sizeof f), static_cast<ssize_t>(sizeof f)) << std::strerror(errno);
  ASSERT_TRUE(wait_for(*io, [](const InceptorSample& x) { return x.axis(Axis::kPedals).updates > 0; }));
  InceptorSample smp;
  io->latest().read(smp);
  EXPECT_NEAR(smp.axis(Axis::kPedals).value, -16384.0 / 32767.0, 1e-6);
  ::close(tx);
}

TEST(CanLab, ErrorFramesDriveTheBusState) {
  const RigSpec rig = can_rig();
  auto io = start_can(rig);
  const int tx = can_tx();
  send(tx, make_canaerospace_float(401, 5, 1, 0.2f));
  ASSERT_TRUE(wait_for(*io, [](const InceptorSample& s) { return s.axis(Axis::kCyclicY).updates > 0; }));
  CanFrame e;
  e.error = true;
  e.len = 8;
  e.id = CAN_ERR_CRTL;
  e.data[1] = CAN_ERR_CRTL_RX_PASSIVE;
  e.data[7] = 130;
  send(tx, e);
  ASSERT_TRUE(wait_for(*io, [](const InceptorSample& s) { return (s.status & kStatusBusWarning) != 0; }));
  e.id = CAN_ERR_BUSOFF;
  e.data[1] = 0;
  send(tx, e);
  ASSERT_TRUE(wait_for(*io, [](const InceptorSample& s) { return (s.status & kStatusBusOff) != 0; }));
  e.id = CAN_ERR_RESTARTED;
  send(tx, e);
  send(tx, make_canaerospace_float(401, 5, 2, 0.3f));
  ASSERT_TRUE(wait_for(*io, [](const InceptorSample& s) {
    return (s.status & (kStatusBusOff | kStatusBusWarning)) == 0 &&
           std::fabs(s.axis(Axis::kCyclicY).value - 0.3f) < 1e-6f;
  }));
  InceptorCounters c;
  io->counters().read(c);
  EXPECT_GE(c.devices[0].error_frames, 3U);
  EXPECT_EQ(c.devices[0].bus_passive, 1U);
  EXPECT_EQ(c.devices[0].bus_off, 1U);
  EXPECT_EQ(c.devices[0].bus_restarts, 1U);
  ::close(tx);
}

TEST(CanLab, FloodIsRejectedAndCountedWithoutStarvingTheThread) {
  const RigSpec rig = can_rig();
  auto io = start_can(rig);
  const int tx = can_tx();
  // cangen-style: back-to-back frames, random ids and data, plus a burst on a bound id.
  std::uint32_t x = 12345;
  auto rnd = [&] { return x = x * 1664525u + 1013904223u; };
  int sent = 0;
  const rt::Nanos t0 = rt::monotonic_now();
  for (int i = 0; i < 20000; ++i) {
    CanFrame f;
    if (i % 2 == 0) {
      f = make_canaerospace_float(401, 5, static_cast<std::uint8_t>(i / 2), 0.01f * static_cast<float>(i % 50));
      if (i % 10 == 0) f.data[4] = 0x7F, f.data[5] = 0xC0;  // NaN
    } else {
      f.id = rnd() & 0x7FF;
      f.len = static_cast<std::uint8_t>(rnd() % 9);
      for (int b = 0; b < 8; ++b) f.data[static_cast<std::size_t>(b)] = static_cast<std::uint8_t>(rnd());
    }
    can_frame raw{};
    raw.can_id = f.id;
    raw.len = f.len;
    std::memcpy(raw.data, f.data.data(), 8);
    if (::write(tx, &raw, sizeof raw) == sizeof raw) ++sent;
  }
  const double flood_s = static_cast<double>(rt::monotonic_now() - t0) * 1e-9;
  lab("can_flood_frames_per_s", sent / flood_s, "1/s");
  // After the flood the next good frame still gets through promptly.
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  send(tx, make_canaerospace_float(401, 5, 77, -0.77f));
  ASSERT_TRUE(
      wait_for(*io, [](const InceptorSample& s) { return std::fabs(s.axis(Axis::kCyclicY).value + 0.77f) < 1e-6f; }));
  InceptorCounters c;
  io->counters().read(c);
  const SourceCounters& d = c.devices[0];
  std::printf("flood: sent %d, frames %llu accepted %llu flood %llu nonfinite %llu sequence %llu kernel drops %llu\n",
              sent, static_cast<unsigned long long>(d.frames), static_cast<unsigned long long>(d.accepted),
              static_cast<unsigned long long>(d.rejected_flood), static_cast<unsigned long long>(d.rejected_nonfinite),
              static_cast<unsigned long long>(d.rejected_sequence), static_cast<unsigned long long>(d.kernel_drops));
  EXPECT_GT(d.rejected_flood + d.kernel_drops, 0U);
  EXPECT_GT(d.rejected_nonfinite, 0U);
  InceptorSample s;
  io->latest().read(s);
  for (const AxisChannel& a : s.axes) EXPECT_TRUE(std::isfinite(a.value));
  ::close(tx);
}

// ---------------------------------------------------------------- uhid
class Uhid {
 public:
  Uhid() {
    fd_ = ::open("/dev/uhid", O_RDWR | O_CLOEXEC);
    if (fd_ < 0) return;
    uhid_event ev{};
    ev.type = UHID_CREATE2;
    std::snprintf(reinterpret_cast<char*>(ev.u.create2.name), sizeof ev.u.create2.name, "hsim lab grip");
    std::snprintf(reinterpret_cast<char*>(ev.u.create2.uniq), sizeof ev.u.create2.uniq, "LAB0001");
    ev.u.create2.rd_size = sizeof testdata::kGripDescriptor;
    ev.u.create2.bus = 0x03;  // BUS_USB
    ev.u.create2.vendor = 0x1209;
    ev.u.create2.product = 0x4853;
    ev.u.create2.version = 1;
    std::memcpy(ev.u.create2.rd_data, testdata::kGripDescriptor, sizeof testdata::kGripDescriptor);
    ok_ = ::write(fd_, &ev, sizeof ev) == static_cast<ssize_t>(sizeof ev);
  }
  ~Uhid() { destroy(); }
  bool ok() const { return fd_ >= 0 && ok_; }
  void report(std::uint16_t x, std::uint16_t y, int rz, std::uint16_t thr, const bool* buttons) {
    uhid_event ev{};
    ev.type = UHID_INPUT2;
    std::uint8_t r[testdata::kGripReportBytes];
    testdata::make_grip_report(r, x, y, rz, thr, buttons);
    ev.u.input2.size = sizeof r;
    std::memcpy(ev.u.input2.data, r, sizeof r);
    [[maybe_unused]] const ssize_t w = ::write(fd_, &ev, sizeof ev);
  }
  void destroy() {
    if (fd_ < 0) return;
    uhid_event ev{};
    ev.type = UHID_DESTROY;
    [[maybe_unused]] const ssize_t w = ::write(fd_, &ev, sizeof ev);
    ::close(fd_);
    fd_ = -1;
  }

 private:
  int fd_ = -1;
  bool ok_ = false;
};

RigSpec hid_rig() {
  RigSpec rig;
  for (DeviceKind k : {DeviceKind::kEvdev, DeviceKind::kHidraw}) {
    DeviceSpec d;
    d.kind = k;
    d.name = k == DeviceKind::kEvdev ? "grip-evdev" : "grip-hidraw";
    d.match.vendor = 0x1209;
    d.match.product = 0x4853;
    d.match.serial = "LAB0001";
    d.period_ms = 0.0;
    AxisBinding a;
    a.axis = Axis::kCyclicY;
    a.input = k == DeviceKind::kEvdev ? 0x00 /* ABS_X */ : (0x01u << 16) | 0x30;
    d.axes.push_back(a);
    a.axis = Axis::kPedals;
    a.input = k == DeviceKind::kEvdev ? 0x05 /* ABS_RZ */ : (0x01u << 16) | 0x35;
    d.axes.push_back(a);
    a.axis = Axis::kCollective;
    a.cal.centred = false;
    a.input = k == DeviceKind::kEvdev ? 0x06 /* ABS_THROTTLE */ : (0x02u << 16) | 0xBB;
    d.axes.push_back(a);
    ButtonBinding b;
    b.button = Button::kTrimRelease;
    b.input = k == DeviceKind::kEvdev ? 0x120 /* BTN_TRIGGER */ : 1;
    d.buttons.push_back(b);
    if (k == DeviceKind::kHidraw) {
      b.button = Button::kAfcsDisengage;  // button 100: beyond what evdev maps for a joystick
      b.input = 100;
      d.buttons.push_back(b);
    }
    rig.devices.push_back(d);
  }
  return rig;
}

bool wait_nodes() {
  for (int i = 0; i < 3000; ++i) {
    bool hidraw = false;
    bool event = false;
    for (const auto& n : list_hidraw_nodes()) hidraw |= n.vendor == 0x1209;
    for (const auto& n : list_evdev_nodes()) event |= n.vendor == 0x1209;
    if (hidraw && event) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return false;
}

TEST(HidLab, UhidJoystickAppearsAsHidrawAndEvdevAndBothReadTheSameAxes) {
  Uhid dev;
  ASSERT_TRUE(dev.ok()) << std::strerror(errno);
  ASSERT_TRUE(wait_nodes());
  for (const auto& n : list_evdev_nodes()) {
    std::printf("evdev %s \"%s\" %04x:%04x uniq %s, %d axes, %d keys\n", n.path.c_str(), n.name.c_str(), n.vendor,
                n.product, n.uniq.c_str(), n.abs_axes, n.keys);
  }
  const RigSpec rig = hid_rig();
  std::vector<std::unique_ptr<InceptorSource>> src;
  for (const auto& d : rig.devices) src.push_back(make_source(d));
  for (auto& s : src) std::printf("%s\n", s->describe().c_str());
  ASSERT_TRUE(src[0]->connected());
  ASSERT_TRUE(src[1]->connected());
  EXPECT_TRUE(dynamic_cast<EvdevSource&>(*src[0]).clock_monotonic());
  {
    // hid-input gives joystick axes fuzz = range / 256 and flat = range / 16;
    // the evdev backend clears both so every count arrives.
    const int fd = ::open(dynamic_cast<EvdevSource&>(*src[0]).path().c_str(), O_RDONLY);
    input_absinfo ai{};
    ASSERT_EQ(::ioctl(fd, EVIOCGABS(ABS_X), &ai), 0);
    EXPECT_EQ(ai.fuzz, 0);
    EXPECT_EQ(ai.flat, 0);
    EXPECT_EQ(ai.minimum, 0);
    EXPECT_EQ(ai.maximum, 65535);
    ::close(fd);
  }
  // Poll each backend directly, one report at a time, and compare.
  const struct {
    std::uint16_t x;
    int rz;
    std::uint16_t thr;
    bool trigger;
  } steps[] = {{0, -1024, 0, true},
               {65535, 1023, 4095, false},
               {16384, -300, 1000, true},
               {16385, -299, 1001, true},
               {40000, 0, 2048, false}};  // one-count moves: no fuzz filter
  bool buttons[128] = {};
  buttons[99] = true;
  for (const auto& st : steps) {
    buttons[0] = st.trigger;
    dev.report(st.x, 1234, st.rz, st.thr, buttons);
    std::this_thread::sleep_for(std::chrono::milliseconds(30));
    SourceOutput ev_out;
    SourceOutput hr_out;
    src[0]->poll(ev_out, rt::monotonic_now());
    src[1]->poll(hr_out, rt::monotonic_now());
    for (Axis a : {Axis::kCyclicY, Axis::kPedals, Axis::kCollective}) {
      const auto i = static_cast<std::size_t>(a);
      ASSERT_TRUE(hr_out.axes[i].fresh);
      ASSERT_TRUE(ev_out.axes[i].fresh) << axis_name(a);
      EXPECT_FLOAT_EQ(ev_out.axes[i].value, hr_out.axes[i].value) << axis_name(a) << " x=" << st.x;
    }
    // evdev reports a key only when it changes; hidraw has every button in every report.
    if ((ev_out.buttons_mask & button_bit(Button::kTrimRelease)) != 0) {
      EXPECT_EQ((ev_out.buttons & button_bit(Button::kTrimRelease)) != 0, st.trigger);
    }
    EXPECT_EQ((hr_out.buttons & button_bit(Button::kTrimRelease)) != 0, st.trigger);
    EXPECT_TRUE((hr_out.buttons & button_bit(Button::kAfcsDisengage)) != 0);  // button 100 via hidraw
  }
}

TEST(HidLab, InputAgeAndUnplugDetection) {
  Uhid dev;
  ASSERT_TRUE(dev.ok());
  ASSERT_TRUE(wait_nodes());
  const RigSpec rig = hid_rig();
  std::vector<std::unique_ptr<InceptorSource>> src;
  for (const auto& d : rig.devices) src.push_back(make_source(d));
  InceptorIoThread io(rig, std::move(src), kLabIo);
  ASSERT_EQ(io.start(), "");
  EXPECT_EQ(io.sched_problem(), "");
  // A 250 Hz device (4 ms, a common USB joystick polling interval) moving
  // continuously; a 2.6 ms dynamics reader computes the input age of what it uses.
  constexpr rt::Nanos kDevicePeriod = 4 * kMs;
  std::atomic<bool> done{false};
  std::thread sender([&] {
    rt::Nanos t = rt::monotonic_now();
    for (int i = 0; !done; ++i) {
      dev.report(static_cast<std::uint16_t>((i * 97) % 65536), 0, 0, 0, nullptr);
      t += kDevicePeriod;
      rt::sleep_until(t);
    }
  });
  InputAgeStats age_evdev;
  rt::Nanos t = rt::monotonic_now();
  for (int k = 0; k < 800; ++k) {
    t += kDynamicsPeriod;
    rt::sleep_until(t);
    InceptorSample s;
    if (io.latest().read(s) == 0 || s.axis(Axis::kCyclicY).updates == 0) continue;
    age_evdev.add(rt::monotonic_now() - s.axis(Axis::kCyclicY).t_kernel_ns);
  }
  done = true;
  sender.join();
  ASSERT_GT(age_evdev.count(), 600U);
  lab("hid_input_age_p50_ms", static_cast<double>(age_evdev.quantile_ns(0.5)) / 1e6, "ms");
  lab("hid_input_age_p99_ms", static_cast<double>(age_evdev.quantile_ns(0.99)) / 1e6, "ms");
  lab("hid_input_age_max_ms", static_cast<double>(age_evdev.max_ns()) / 1e6, "ms");
  lab("hid_input_age_p99_within_bound", age_evdev.quantile_ns(0.99) <= kDynamicsPeriod + kDevicePeriod ? 1.0 : 0.0,
      "bool");

  // Unplug: destroy the uhid device; both backends must notice within 50 ms
  // of the device being gone. UHID_DESTROY is synchronous (the write returns
  // after hid_destroy_device has removed the hidraw and evdev nodes), so the
  // device is gone when the call returns. The call itself is the kernel's
  // teardown, not the backends' detection: under TCG on a loaded host it has
  // taken 56 ms on its own, so it is reported apart and not in the bound.
  const rt::Nanos t_unplug = rt::monotonic_now();
  dev.destroy();
  const rt::Nanos t_gone = rt::monotonic_now();
  lab("uhid_destroy_call_ms", static_cast<double>(t_gone - t_unplug) / 1e6, "ms");
  ASSERT_TRUE(wait_for(
      io,
      [](const InceptorSample& s) {
        return (s.status & kStatusDeviceLost) != 0 && s.axis(Axis::kCyclicY).state == ChannelState::kStale;
      },
      1000));
  InceptorCounters c;
  for (int i = 0; i < 1000; ++i) {
    io.counters().read(c);
    if (!c.connected[0] && !c.connected[1]) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  const rt::Nanos t_detected = rt::monotonic_now();
  const rt::Nanos detected = t_detected - t_gone;
  EXPECT_FALSE(c.connected[0]);
  EXPECT_FALSE(c.connected[1]);
  lab("unplug_detected_from_destroy_call_ms", static_cast<double>(t_detected - t_unplug) / 1e6, "ms");
  lab("unplug_detected_ms", static_cast<double>(detected) / 1e6, "ms");
  EXPECT_LE(detected, 50 * kMs);
  // Replug: the same identity comes back and the mapping is restored.
  Uhid again;
  ASSERT_TRUE(again.ok());
  ASSERT_TRUE(wait_nodes());
  std::this_thread::sleep_for(std::chrono::milliseconds(400));  // > rescan_ms
  again.report(65535, 0, 0, 0, nullptr);
  ASSERT_TRUE(wait_for(io, [](const InceptorSample& s) {
    return s.axis(Axis::kCyclicY).state == ChannelState::kValid && s.axis(Axis::kCyclicY).value == 1.0f &&
           (s.status & kStatusDeviceLost) == 0;
  }));
  io.counters().read(c);
  EXPECT_EQ(c.devices[0].reconnects, 1U);
  EXPECT_EQ(c.devices[1].reconnects, 1U);
}

}  // namespace
}  // namespace hsim::hal
