// Cost of one contact evaluation of all legs (target: under 1 us for the
// three legs of the example gear, one evaluation per 2.6 ms step).
#include <benchmark/benchmark.h>

#include <string>

#include "config/contact_config.hpp"
#include "config/toml_reader.hpp"
#include "contact/contact_model.hpp"

namespace {

using hsim::contact::ContactModel;
using hsim::contact::ContactOptions;
using hsim::contact::ContactState;
using hsim::contact::Surface;
using hsim::contact::SurfaceKind;
using hsim::frames::Quat;
using hsim::frames::Vec3;

std::vector<hsim::contact::LegParams> legs() {
  hsim::config::Document doc(std::string(HSIM_SOURCE_DIR) + "/config/aircraft/gear_example.toml");
  return hsim::config::read_landing_gear(doc.root());
}

// A moving, rolled deck and the aircraft resting on it (all legs in contact).
struct Scene {
  hsim::common::DeckState deck;
  hsim::common::BodyKinematics body;
  Surface sea{SurfaceKind::kSea, 8.0};
  explicit Scene(const ContactModel& m, double cg_offset_m) {
    deck.q_world_deck = Quat(Eigen::AngleAxisd(0.03, Vec3::UnitX()));
    deck.omega_world_radps = Vec3(0.02, 0.001, 0.0);
    deck.spot_velocity_ned_mps = Vec3(6.0, 0.1, -0.8);
    deck.spot_acceleration_ned_mps2 = Vec3(0.0, 0.2, 0.5);
    body.q_world_body = deck.q_world_deck;
    body.position_ned_m = deck.q_world_deck *
                          Vec3(0.0, 0.0, -m.leg(1).position_body_m.z() + m.leg(1).static_deflection_m() + cg_offset_m);
    body.velocity_ned_mps = deck.velocity_at(body.position_ned_m);
    body.omega_body_radps = Vec3(0.02, 0.0, 0.0);
  }
};

void run(benchmark::State& st, ContactOptions opt, double cg_offset_m) {
  const ContactModel model(legs(), opt);
  const Scene s(model, cg_offset_m);
  ContactState cs;
  for (auto _ : st) {
    const auto r = model.evaluate(cs, s.body, s.deck, s.sea, 2.6e-3);
    benchmark::DoNotOptimize(r.force_body_N);
    benchmark::ClobberMemory();
  }
  st.counters["legs"] = static_cast<double>(model.leg_count());
}

// Three legs on the deck, one evaluation per step (the configuration used).
void BM_EvaluateAllLegsOnDeck(benchmark::State& st) { run(st, ContactOptions{}, 0.0); }
BENCHMARK(BM_EvaluateAllLegsOnDeck);

// Airborne 5 m above the deck: every leg rejected cheaply.
void BM_EvaluateAirborne(benchmark::State& st) { run(st, ContactOptions{}, -5.0); }
BENCHMARK(BM_EvaluateAirborne);

// For comparison: ten 0.26 ms sub-steps per 2.6 ms step.
void BM_EvaluateAllLegsOnDeckSubstepped(benchmark::State& st) { run(st, ContactOptions{0.26e-3}, 0.0); }
BENCHMARK(BM_EvaluateAllLegsOnDeckSubstepped);

}  // namespace
