// Cost of the visual path: encoding each protocol, and VisualLink::send to a
// listening receiver, to an absent one (ECONNREFUSED path) and to all four
// protocols at once. Budget of the visual job: 200 us (design table).
// "An absent receiver costs nothing" reads here as: the absent-receiver send
// costs no more than the present-receiver send.
#include <benchmark/benchmark.h>

#include "hal/visual/visual_codec.hpp"
#include "hal/visual/visual_geodesy.hpp"
#include "hal/visual/visual_link.hpp"
#include "udp_receiver.hpp"

namespace {

using namespace hsim::hal;

VisualFrame sample_frame() {
  VisualFrame f;
  f.heli.position_ned_m = {120.0, -40.0, -25.0};
  f.heli.q_world_body = {0.99, 0.01, 0.02, 0.14};
  f.heli.velocity_ned_mps = {8.0, 1.0, 0.5};
  f.heli.blade_count = 5;
  f.ship.position_ned_m = {150.0, -30.0, 0.0};
  f.ship.q_world_ship = {0.98, 0.01, 0.0, 0.2};
  complete_visual_frame(f, {0.874, -0.088, 0.0});
  return f;
}

void BM_EncodeHsimVisual(benchmark::State& st) {
  const VisualFrame f = sample_frame();
  std::array<std::byte, kHsimVisualBytes> b{};
  for (auto _ : st) benchmark::DoNotOptimize(encode_hsim_visual(f, b));
}
BENCHMARK(BM_EncodeHsimVisual);

void BM_EncodeFgNetFdm(benchmark::State& st) {
  const VisualFrame f = sample_frame();
  std::array<std::byte, kFgNetFdmBytes> b{};
  for (auto _ : st) benchmark::DoNotOptimize(encode_fgnetfdm(f, b));
}
BENCHMARK(BM_EncodeFgNetFdm);

void BM_EncodeFgMpShip(benchmark::State& st) {
  const VisualFrame f = sample_frame();
  FgMpIdentity id;
  id.set("SHIP", "Models/ship.xml");
  std::array<std::byte, kFgMpShipBytes> b{};
  for (auto _ : st) benchmark::DoNotOptimize(encode_fg_mp_ship(f, id, b));
}
BENCHMARK(BM_EncodeFgMpShip);

void BM_CompleteFrame(benchmark::State& st) {
  VisualFrame f = sample_frame();
  for (auto _ : st) {
    complete_visual_frame(f, {0.874, -0.088, 0.0});
    benchmark::DoNotOptimize(f.heli.latitude_rad);
  }
}
BENCHMARK(BM_CompleteFrame);

void BM_SendHsimVisualReceiverPresent(benchmark::State& st) {
  hsim::test::UdpReceiver rx;
  VisualLinkConfig c;
  c.destinations = {{VisualProtocol::kHsimVisual, "127.0.0.1", rx.port()}};
  VisualLink link(c);
  const VisualFrame f = sample_frame();
  std::uint64_t n = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(link.send(f));
    if (++n % 128 == 0) {
      st.PauseTiming();
      rx.drain();
      st.ResumeTiming();
    }
  }
}
BENCHMARK(BM_SendHsimVisualReceiverPresent);

void BM_SendHsimVisualReceiverAbsent(benchmark::State& st) {
  VisualLinkConfig c;
  c.destinations = {{VisualProtocol::kHsimVisual, "127.0.0.1", hsim::test::closed_port()}};
  VisualLink link(c);
  const VisualFrame f = sample_frame();
  for (auto _ : st) benchmark::DoNotOptimize(link.send(f));
  st.counters["refused_fraction"] =
      static_cast<double>(link.stats(0).dropped_refused.load()) / static_cast<double>(link.frames());
}
BENCHMARK(BM_SendHsimVisualReceiverAbsent);

void BM_SendAllProtocols(benchmark::State& st) {
  hsim::test::UdpReceiver a, b, c, d;
  VisualLinkConfig cfg;
  cfg.destinations = {{VisualProtocol::kHsimVisual, "127.0.0.1", a.port()},
                      {VisualProtocol::kFlightGearFdm, "127.0.0.1", b.port()},
                      {VisualProtocol::kFlightGearShip, "127.0.0.1", c.port()},
                      {VisualProtocol::kXPlane, "127.0.0.1", d.port()}};
  cfg.fg_ship_model = "Models/ship.xml";
  VisualLink link(cfg);
  const VisualFrame f = sample_frame();
  std::uint64_t n = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(link.send(f));
    if (++n % 64 == 0) {
      st.PauseTiming();
      a.drain();
      b.drain();
      c.drain();
      d.drain();
      st.ResumeTiming();
    }
  }
}
BENCHMARK(BM_SendAllProtocols);

}  // namespace
