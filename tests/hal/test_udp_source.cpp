// The UDP backend on loopback, through the real I/O thread and Latest<>.
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include "hal/inceptors/inceptor_io_thread.hpp"
#include "hal/inceptors/udp_inceptor_source.hpp"

namespace hsim::hal {
namespace {

int sender(const char* from_addr) {
  const int s = ::socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  inet_pton(AF_INET, from_addr, &a.sin_addr);
  ::bind(s, reinterpret_cast<sockaddr*>(&a), sizeof a);
  return s;
}

void send_to(int s, std::uint16_t port, const UdpInceptorDatagram& d) {
  std::uint8_t buf[kUdpInceptorBytes];
  encode_udp_inceptor(d, buf);
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(port);
  inet_pton(AF_INET, "127.0.0.1", &to.sin_addr);
  ::sendto(s, buf, sizeof buf, 0, reinterpret_cast<sockaddr*>(&to), sizeof to);
}

template <typename Pred>
bool wait_for(const rt::Latest<InceptorSample>& l, Pred p) {
  for (int i = 0; i < 400; ++i) {
    InceptorSample s;
    if (l.read(s) != 0 && p(s)) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

TEST(UdpSource, LoopbackPeersSequenceAndRejection) {
  RigSpec rig;
  DeviceSpec d;
  d.name = "ios";
  d.kind = DeviceKind::kUdp;
  d.port = 0;  // any free port
  d.peers = {"127.0.0.1"};
  d.period_ms = 10.0;
  add_default_bindings(d);
  rig.devices.push_back(d);
  auto src = std::make_unique<UdpInceptorSource>(d);
  UdpInceptorSource* udp = src.get();
  ASSERT_GE(udp->fd(), 0) << udp->describe();
  const std::uint16_t port = udp->bound_port();
  std::vector<std::unique_ptr<InceptorSource>> sources;
  sources.push_back(std::move(src));
  InceptorIoThread io(rig, std::move(sources));
  ASSERT_EQ(io.start(), "");

  const int good = sender("127.0.0.1");
  const int stranger = sender("127.0.0.2");  // loopback too, but not a configured peer
  UdpInceptorDatagram m;
  m.valid_mask = 0xF | kUdpValidButtons;
  m.axes = {0.5f, -0.25f, 0.8f, 0.1f};
  m.buttons = button_bit(Button::kAfcsEngage);
  m.sequence = 10;
  m.send_time_ns = rt::monotonic_now();
  send_to(good, port, m);
  ASSERT_TRUE(wait_for(io.latest(), [](const InceptorSample& s) { return s.axis(Axis::kCyclicX).updates >= 1; }));
  InceptorSample s;
  io.latest().read(s);
  EXPECT_FLOAT_EQ(s.axis(Axis::kCyclicX).value, 0.5f);
  EXPECT_FLOAT_EQ(s.axis(Axis::kCollective).value, 0.8f);
  EXPECT_TRUE(s.pressed(Button::kAfcsEngage));
  EXPECT_EQ(s.axis(Axis::kCyclicX).state, ChannelState::kValid);
  // Kernel receive time (SO_TIMESTAMPNS, converted) lies between send and read.
  EXPECT_GE(s.t_kernel_ns, m.send_time_ns);
  EXPECT_LE(s.t_kernel_ns, s.t_read_ns);

  UdpInceptorDatagram evil = m;
  evil.sequence = 11;
  evil.axes[0] = -1.0f;
  send_to(stranger, port, evil);  // wrong peer
  m.sequence = 10;
  send_to(good, port, m);  // duplicate sequence
  UdpInceptorDatagram nan = m;
  nan.sequence = 12;
  nan.axes[1] = std::numeric_limits<float>::infinity();
  send_to(good, port, nan);  // non-finite
  m.sequence = 15;           // 11..14 lost
  m.axes[0] = 0.0f;
  send_to(good, port, m);
  ASSERT_TRUE(wait_for(io.latest(), [](const InceptorSample& x) { return x.axis(Axis::kCyclicX).value == 0.0f; }));
  InceptorCounters c;
  ASSERT_TRUE(wait_for(io.latest(), [&](const InceptorSample&) {
    io.counters().read(c);
    return c.devices[0].frames >= 5;
  }));
  EXPECT_EQ(c.devices[0].rejected_peer, 1U);
  EXPECT_EQ(c.devices[0].rejected_sequence, 1U);
  EXPECT_EQ(c.devices[0].rejected_nonfinite, 1U);
  EXPECT_EQ(c.devices[0].sequence_gaps, 4U);  // 11..14: 12 was rejected before its sequence counted
  EXPECT_EQ(c.devices[0].accepted, 2U);
  // Silence: stale after 30 ms, failed after 500 ms, from the I/O thread's timer alone.
  ASSERT_TRUE(wait_for(io.latest(), [](const InceptorSample& x) { return x.failsafe == FailSafe::kHoldAttitude; }));
  io.latest().read(s);
  EXPECT_EQ(s.axis(Axis::kCyclicX).state, ChannelState::kFailed);
  EXPECT_FLOAT_EQ(s.axis(Axis::kCyclicX).value, 0.0f);  // last valid value held
  io.stop();
  ::close(good);
  ::close(stranger);
}

TEST(UdpSource, BindsLoopbackByDefault) {
  DeviceSpec d;
  d.kind = DeviceKind::kUdp;
  d.port = 0;
  UdpInceptorSource s(d);
  sockaddr_in a{};
  socklen_t len = sizeof a;
  ASSERT_EQ(::getsockname(s.fd(), reinterpret_cast<sockaddr*>(&a), &len), 0);
  EXPECT_EQ(ntohl(a.sin_addr.s_addr), 0x7F000001U);
}

}  // namespace
}  // namespace hsim::hal
