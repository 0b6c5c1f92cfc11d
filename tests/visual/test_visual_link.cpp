// VisualLink over loopback: several protocols at once, an absent receiver, a
// receiver that disappears mid-run, a receiver that never reads, and no
// allocation per send. No timing is asserted (shared machines); "costs
// nothing" is checked as: every send() returns, nothing is sent twice,
// nothing waits, every drop is counted.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "hal/visual/visual_codec.hpp"
#include "hal/visual/visual_link.hpp"
#include "rt/alloc_counter.hpp"
#include "rt/time.hpp"
#include "udp_receiver.hpp"

namespace {

using namespace hsim::hal;
using hsim::test::UdpReceiver;

VisualFrame frame_n(std::uint64_t n) {
  VisualFrame f;
  f.seq = n;
  f.tick = 6 * n;
  f.sim_time_s = 0.0156 * static_cast<double>(n);
  f.heli.latitude_rad = 0.8;
  f.heli.longitude_rad = -0.1;
  f.heli.altitude_m = 20.0 + static_cast<double>(n);
  f.heli.rotor_azimuth_rad = 0.1 * static_cast<double>(n);
  f.heli.cyclic_longitudinal = 0.25;
  return f;
}

VisualLinkConfig one(VisualProtocol p, std::uint16_t port) {
  VisualLinkConfig c;
  c.destinations.push_back({p, "127.0.0.1", port});
  return c;
}

std::uint64_t total(const VisualLink& l) {
  std::uint64_t n = 0;
  for (std::size_t i = 0; i < l.destination_count(); ++i) {
    const auto& s = l.stats(i);
    n += s.datagrams_sent + s.dropped_refused + s.dropped_would_block + s.errors;
  }
  return n;
}

TEST(VisualLink, HsimVisualArrivesWithItsSendTime) {
  UdpReceiver rx;
  ASSERT_TRUE(rx.ok());
  VisualLink link(one(VisualProtocol::kHsimVisual, rx.port()));
  const auto before = hsim::rt::monotonic_now();
  const VisualSendResult r = link.send(frame_n(7));
  const auto after = hsim::rt::monotonic_now();
  EXPECT_EQ(r.datagrams_sent, 1u);
  EXPECT_EQ(r.datagrams_dropped, 0u);
  EXPECT_LE(before, r.first_send_begin_ns);
  EXPECT_LE(r.first_send_begin_ns, r.first_send_end_ns);
  EXPECT_LE(r.first_send_end_ns, after);
  const auto d = rx.receive();
  ASSERT_EQ(d.size(), kHsimVisualBytes);
  VisualFrame got;
  ASSERT_EQ(decode_hsim_visual(d, got), HsimDecodeStatus::kOk);
  EXPECT_EQ(got.seq, 7u);
  EXPECT_EQ(got.heli.altitude_m, 27.0);
  EXPECT_EQ(got.t.visual_send_ns, r.first_send_begin_ns);
}

TEST(VisualLink, AllProtocolsAtOnce) {
  UdpReceiver hs, fg, fgs, xp;
  VisualLinkConfig c;
  c.destinations = {{VisualProtocol::kHsimVisual, "127.0.0.1", hs.port()},
                    {VisualProtocol::kFlightGearFdm, "127.0.0.1", fg.port()},
                    {VisualProtocol::kFlightGearShip, "127.0.0.1", fgs.port()},
                    {VisualProtocol::kXPlane, "127.0.0.1", xp.port()}};
  c.fg_ship_callsign = "FREMM";
  c.fg_ship_model = "Models/Ships/frigate.xml";
  c.xplane_override_period_frames = 2;
  VisualLink link(c);
  // Frame 0 refreshes the X-Plane overrides: VEHX heli + VEHX ship + 2 overrides + 4 values.
  EXPECT_EQ(link.send(frame_n(0)).datagrams_sent, 1u + 1u + 1u + 8u);
  EXPECT_EQ(link.send(frame_n(1)).datagrams_sent, 1u + 1u + 1u + 6u);
  EXPECT_EQ(hs.receive().size(), kHsimVisualBytes);
  const auto f = fg.receive();
  ASSERT_EQ(f.size(), kFgNetFdmBytes);
  std::array<std::byte, kFgNetFdmBytes> want{};
  encode_fgnetfdm(frame_n(0), want);
  EXPECT_TRUE(std::equal(f.begin(), f.end(), want.begin()));
  EXPECT_EQ(fgs.receive().size(), kFgMpShipBytes);
  std::size_t vehx = 0, dref = 0;
  for (auto d = xp.receive(); !d.empty(); d = xp.receive(100)) {
    if (d.size() == kXPlaneVehxBytes) ++vehx;
    if (d.size() == kXPlaneDrefBytes) ++dref;
  }
  EXPECT_EQ(vehx, 4u);
  EXPECT_EQ(dref, (2u + 4u) + 4u);  // frame 0: overrides and values; frame 1: values
  EXPECT_EQ(link.frames(), 2u);
}

TEST(VisualLink, EveryFramesSendsOneFrameInN) {
  // An image generator slower than the visual rate gets frames 0, N, 2N, ...; the
  // others every frame. X-Plane's overrides are refreshed every period of its own frames.
  UdpReceiver hs, fg, xp;
  VisualLinkConfig c;
  c.destinations = {{VisualProtocol::kHsimVisual, "127.0.0.1", hs.port()},
                    {VisualProtocol::kFlightGearFdm, "127.0.0.1", fg.port(), 3},
                    {VisualProtocol::kXPlane, "127.0.0.1", xp.port(), 2}};
  c.xplane_ship_index = -1;
  c.xplane_override_period_frames = 2;
  VisualLink link(c);
  for (std::uint64_t k = 0; k < 7; ++k) link.send(frame_n(k));
  std::size_t n_hs = 0, n_fg = 0, n_vehx = 0, n_dref = 0;
  for (auto d = hs.receive(); !d.empty(); d = hs.receive(100)) ++n_hs;
  for (auto d = fg.receive(); !d.empty(); d = fg.receive(100)) ++n_fg;
  for (auto d = xp.receive(); !d.empty(); d = xp.receive(100)) (d.size() == kXPlaneVehxBytes ? n_vehx : n_dref) += 1;
  EXPECT_EQ(n_hs, 7u);
  EXPECT_EQ(n_fg, 3u) << "frames 0, 3, 6";
  EXPECT_EQ(n_vehx, 4u) << "frames 0, 2, 4, 6";
  EXPECT_EQ(n_dref, 4u * 4u + 2u * 2u) << "4 values each time, the 2 overrides on its frames 0 and 2";
  EXPECT_EQ(link.stats(1).datagrams_sent.load(), 3u);
  EXPECT_EQ(link.frames(), 7u);
}

TEST(VisualLink, XPlaneKeepsTheScenariosClock) {
  // With the overrides (every override period), X-Plane's clock is set from the
  // frame's UTC: off the PC's clock, day of the year, seconds since midnight.
  UdpReceiver xp;
  VisualLinkConfig c = one(VisualProtocol::kXPlane, xp.port());
  c.xplane_ship_index = -1;
  c.xplane_override_period_frames = 64;
  VisualLink link(c);
  VisualFrame f = frame_n(0);
  f.utc_s = 1782028812.5;  // 2026-06-21T08:00:12.5Z: day 171 of the year (1 January = 0), 28812.5 s
  link.send(f);
  link.send(frame_n(1));  // not an override frame: no clock
  std::map<std::string, std::vector<float>> drefs;
  for (auto d = xp.receive(); !d.empty(); d = xp.receive(100)) {
    if (d.size() != kXPlaneDrefBytes) continue;
    float v = 0.0f;
    std::memcpy(&v, d.data() + 5, 4);  // little endian on this machine, as on the wire
    drefs[std::string(reinterpret_cast<const char*>(d.data()) + 9)].push_back(v);
  }
  ASSERT_EQ(drefs["sim/time/use_system_time"].size(), 1u);
  EXPECT_EQ(drefs["sim/time/use_system_time"][0], 0.0f);
  ASSERT_EQ(drefs["sim/time/local_date_days"].size(), 1u);
  EXPECT_EQ(drefs["sim/time/local_date_days"][0], 171.0f);
  ASSERT_EQ(drefs["sim/time/zulu_time_sec"].size(), 1u);
  EXPECT_EQ(drefs["sim/time/zulu_time_sec"][0], 28812.5f);
  EXPECT_EQ(drefs["sim/joystick/yoke_pitch_ratio"].size(), 2u);  // the values, every frame
}

TEST(VisualLink, AbsentReceiverIsCountedNotWaitedFor) {
  VisualLink link(one(VisualProtocol::kHsimVisual, hsim::test::closed_port()));
  constexpr int kFrames = 2000;
  std::uint64_t dropped = 0;
  for (int i = 0; i < kFrames; ++i) dropped += link.send(frame_n(static_cast<std::uint64_t>(i))).datagrams_dropped;
  const auto& s = link.stats(0);
  EXPECT_EQ(total(link), static_cast<std::uint64_t>(kFrames));  // every datagram accounted for once
  // On loopback the kernel answers with ICMP port unreachable at once, so the
  // connected socket reports ECONNREFUSED on the following send.
  EXPECT_GT(s.dropped_refused.load(), 0u);
  EXPECT_EQ(s.dropped_refused.load(), dropped);
  EXPECT_EQ(s.errors.load(), 0u);
}

TEST(VisualLink, ReceiverThatDisappearsMidRun) {
  auto rx = std::make_unique<UdpReceiver>();
  VisualLink link(one(VisualProtocol::kFlightGearFdm, rx->port()));
  for (std::uint64_t i = 0; i < 100; ++i) EXPECT_EQ(link.send(frame_n(i)).datagrams_sent, 1u);
  EXPECT_EQ(rx->drain(), 100u);
  rx.reset();  // the image generator goes away
  for (std::uint64_t i = 100; i < 1100; ++i) link.send(frame_n(i));
  const auto& s = link.stats(0);
  EXPECT_EQ(total(link), 1100u);
  EXPECT_GT(s.dropped_refused.load(), 0u);
  EXPECT_EQ(s.errors.load(), 0u);
}

TEST(VisualLink, ReceiverThatNeverReadsDoesNotBlockTheSender) {
  UdpReceiver rx;  // bound, never read: its queue fills and the kernel drops at the receiver
  VisualLink link(one(VisualProtocol::kHsimVisual, rx.port()));
  constexpr std::uint64_t kFrames = 20'000;  // about 13.6 MB, far above a default receive buffer
  for (std::uint64_t i = 0; i < kFrames; ++i) link.send(frame_n(i));
  const auto& s = link.stats(0);
  EXPECT_EQ(total(link), kFrames);
  EXPECT_EQ(s.errors.load(), 0u);
  EXPECT_GT(s.datagrams_sent.load(), 0u);
  const std::size_t queued = rx.drain();
  EXPECT_GT(queued, 0u);
  EXPECT_LT(queued, kFrames);  // the rest was dropped by the kernel, not waited for
}

TEST(VisualLink, SendAllocatesNothing) {
  UdpReceiver a, b, c;
  VisualLinkConfig cfg;
  cfg.destinations = {{VisualProtocol::kHsimVisual, "127.0.0.1", a.port()},
                      {VisualProtocol::kXPlane, "127.0.0.1", b.port()},
                      {VisualProtocol::kFlightGearFdm, "127.0.0.1", hsim::test::closed_port()},
                      {VisualProtocol::kFlightGearShip, "127.0.0.1", c.port()}};
  cfg.fg_ship_model = "Models/Ships/frigate.xml";
  VisualLink link(cfg);
  link.send(frame_n(0));
  std::uint64_t allocs = 0;
  {
    hsim::rt::alloc_counter::Scope scope;
    for (std::uint64_t i = 1; i <= 1000; ++i) {
      VisualFrame f = frame_n(i);
      f.utc_s = 1782028800.0 + 0.0156 * static_cast<double>(i);  // X-Plane's clock goes out too
      link.send(f);
    }
    allocs = scope.allocations();
  }
  EXPECT_EQ(allocs, 0u);
}

TEST(VisualLink, ConstructionRejectsBadDestinations) {
  EXPECT_THROW(VisualLink(one(VisualProtocol::kHsimVisual, 0)), VisualLinkError);
  VisualLinkConfig c = one(VisualProtocol::kHsimVisual, 5600);
  c.destinations[0].host = "localhost";  // numeric only: no resolver at run time
  EXPECT_THROW(VisualLink{c}, VisualLinkError);
  EXPECT_THROW(VisualLink(one(VisualProtocol::kFlightGearShip, 5000)), VisualLinkError);  // no model
  // A bad second destination: the first one's socket is closed again.
  auto open_fds = [] {
    std::size_t n = 0;
    for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator("/proc/self/fd")) ++n;
    return n;
  };
  const std::size_t before = open_fds();
  VisualLinkConfig two;
  two.destinations = {{VisualProtocol::kHsimVisual, "127.0.0.1", 5600},
                      {VisualProtocol::kHsimVisual, "not-an-ip", 5600}};
  EXPECT_THROW(VisualLink{two}, VisualLinkError);
  EXPECT_EQ(open_fds(), before);
  VisualProtocol p{};
  EXPECT_TRUE(parse_visual_protocol("flightgear-ship", p));
  EXPECT_EQ(p, VisualProtocol::kFlightGearShip);
  EXPECT_FALSE(parse_visual_protocol("fgfs", p));
}

}  // namespace
