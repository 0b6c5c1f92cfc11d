// Cost of the ship per dynamics step (2.6 ms), amortised over the wave-sum
// nodes, with the default sea (100 frequencies x 24 directions), sea state 5,
// 12 kt, waves at 150 deg relative. Target: deck state per step <= 5 us.
#include <benchmark/benchmark.h>

#include "ship/ship_model.hpp"

namespace {

using namespace hsim::ship;

ShipModel make_ship(const Params& p) {
  SeaParams sp;
  SeaParams::from_sea_state(5, sp);
  sp.toward_deg = 150.0;
  sp.seed = 7;
  ShipModel ship(p, Sea(sp));
  ship.reset(0.0, 0.0, 0.0, 12.0 * 1852.0 / 3600.0);
  return ship;
}

// step() + deck(): what the dynamics task calls every tick.
void BM_ShipStepAndDeck(benchmark::State& state) {
  Params p = default_frigate();
  p.waves.update_interval_s = static_cast<double>(state.range(0)) * 1e-3;
  ShipModel ship = make_ship(p);
  const std::uint64_t n0 = ship.nodes_evaluated();
  for (auto _ : state) {
    ship.step(2.6e-3);
    hsim::common::DeckState d = ship.deck();
    benchmark::DoNotOptimize(d);
  }
  state.counters["nodes_per_step"] =
      static_cast<double>(ship.nodes_evaluated() - n0) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_ShipStepAndDeck)->Arg(100)->Arg(50)->Arg(26)->Unit(benchmark::kMicrosecond)->MinTime(2.0);

// The same while turning (RAO coefficients refreshed round-robin).
void BM_ShipStepAndDeckTurning(benchmark::State& state) {
  Params p = default_frigate();
  ShipModel ship = make_ship(p);
  bool port = false;
  std::int64_t i = 0;
  for (auto _ : state) {
    if (++i % 20000 == 0) port = !port;
    ship.set_command({12.0 * 1852.0 / 3600.0, port ? -0.5 : 0.5});
    ship.step(2.6e-3);
    hsim::common::DeckState d = ship.deck();
    benchmark::DoNotOptimize(d);
  }
}
BENCHMARK(BM_ShipStepAndDeckTurning)->Unit(benchmark::kMicrosecond)->MinTime(2.0);

// One wave-sum node alone (all components, 8 channels).
void BM_WaveNode(benchmark::State& state) {
  Params p = default_frigate();
  p.waves.update_interval_s = 1e-3;  // every 2.6 ms step crosses 2-3 nodes
  ShipModel ship = make_ship(p);
  const std::uint64_t n0 = ship.nodes_evaluated();
  for (auto _ : state) ship.step(1e-3);
  state.counters["us_per_node"] = benchmark::Counter(static_cast<double>(ship.nodes_evaluated() - n0),
                                                     benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["us_per_node"] = benchmark::Counter(static_cast<double>(ship.nodes_evaluated() - n0),
                                                     benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_WaveNode)->Unit(benchmark::kMicrosecond);

// Sea elevation at one point (the full sum): the helicopter's sea surface.
void BM_SeaElevation(benchmark::State& state) {
  SeaParams sp;
  SeaParams::from_sea_state(5, sp);
  const Sea sea(sp);
  double t = 0.0;
  for (auto _ : state) {
    t += 2.6e-3;
    benchmark::DoNotOptimize(sea.elevation_m(10.0, 20.0, t));
  }
}
BENCHMARK(BM_SeaElevation)->Unit(benchmark::kMicrosecond);

}  // namespace
