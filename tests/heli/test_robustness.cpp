// Faults become statuses, step() never allocates, and the model stays
// bounded and answers its controls with the right signs.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include <Eigen/Core>

#include "heli/manoeuvre.hpp"
#include "heli_test_support.hpp"
#include "rt/alloc_counter.hpp"

namespace hsim::heli {
namespace {

const Model& aw101_model() {
  static const Model m(test::aw101());
  return m;
}

const TrimResult& trim_80kt(TrimTarget* target_out = nullptr) {
  static TrimTarget t = [] {
    TrimTarget x;
    x.speed_kt = 80.0;
    x.altitude_m = 914.4;  // 3,000 ft, the reference paper's doublet condition
    return x;
  }();
  static const TrimResult r = trim(aw101_model(), t);
  if (target_out != nullptr) *target_out = t;
  return r;
}

TEST(Robustness, NanInputsAndStatesBecomeNamedStatuses) {
  const Model& m = aw101_model();
  State s = m.initial_state(Vec3(0, 0, -100), Vec3::Zero(), 0.0);
  Inputs in;
  in.env.altitude_m = 100;
  in.controls.theta0_rad = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(m.step(s, in, m.nominal_dt_s()), Status::nan_input);
  in.controls.theta0_rad = 0.2;
  in.external_force_body_N.x() = std::numeric_limits<double>::infinity();
  EXPECT_EQ(m.step(s, in, m.nominal_dt_s()), Status::nan_input);
  in.external_force_body_N.setZero();
  const State good = s;
  s.rotor.flap_rate_radps[2] = std::numeric_limits<double>::quiet_NaN();
  const Status st = m.step(s, in, m.nominal_dt_s());
  EXPECT_NE(st, Status::ok);
  EXPECT_STRNE(to_string(st), "ok");
  s = good;
  s.rotor.inflow[0] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(m.step(s, in, m.nominal_dt_s()), Status::ok);
  // Divergence: an absurd rotor speed is reported, not integrated.
  s = good;
  s.rotor.speed_radps = 100.0;
  EXPECT_NE(m.step(s, in, m.nominal_dt_s()), Status::ok);
  EXPECT_EQ(m.step(s = good, in, m.nominal_dt_s()), Status::ok);
}

TEST(Robustness, StepDoesNotAllocate) {
  const Model& m = aw101_model();
  State s = m.initial_state(Vec3(0, 0, -100), Vec3(30, 0, 0), 0.0);
  Inputs in;
  in.env.altitude_m = 100;
  in.controls = trim_guess(m, TrimTarget{});
  Outputs out;
  Eigen::internal::set_is_malloc_allowed(false);
  std::uint64_t allocations = 0;
  {
    rt::alloc_counter::Scope scope;
    for (int i = 0; i < 500; ++i) (void)m.step(s, in, m.nominal_dt_s(), &out);
    allocations = scope.allocations();
  }
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_EQ(allocations, 0u);
}

TEST(Robustness, SixtySecondsFromTrimStayBounded) {
  // Open loop from trim (no AFCS): a bare helicopter's hover oscillation and
  // phugoid are unstable (Padfield 2007, ch. 4), so the aircraft wanders
  // away from trim; the test asks for what the integration owes: every
  // step ok (finite, blades inside their 60 deg limit), rates below 1 rad/s, and the
  // rotor speed within the governed +-10 % (it droops when the wandering
  // aircraft asks for more than the installed power).
  TrimTarget t;
  for (double kt : {0.0, 80.0, 130.0}) {
    t.speed_kt = kt;
    t.altitude_m = 914.4;
    const TrimResult r = trim(aw101_model(), t);
    ASSERT_TRUE(r.converged) << kt << " kt: " << r.message;
    DoubletSpec none;
    none.amplitude = 0.0;
    none.duration_s = 60.0;
    const DoubletResult d = fly_doublet(aw101_model(), r, t, none, 50);
    EXPECT_EQ(d.status, Status::ok) << kt << " kt: " << to_string(d.status);
    for (const Sample& s : d.samples) {
      ASSERT_LT(s.rates_body_radps.norm(), 1.0) << kt << " kt at " << s.time_s << " s";
      ASSERT_NEAR(s.rotor_speed_radps, 21.98, 0.10 * 21.98) << kt << " kt at " << s.time_s << " s";
    }
  }
}

double first_peak(const DoubletResult& d, int axis, double from_s, double to_s) {
  double best = 0.0;
  for (const Sample& s : d.samples) {
    if (s.time_s < from_s || s.time_s > to_s) continue;
    const double v = s.rates_body_radps(axis);
    if (std::fabs(v) > std::fabs(best)) best = v;
  }
  return best;
}

TEST(Doublets, OnAxisResponsesHaveTheRightSigns) {
  // Forward cyclic pitches the nose down, right cyclic rolls right, right
  // pedal yaws the nose right, collective up climbs: the first half-cycle of
  // each response (from the start to the middle of the doublet) has the
  // sign of the input (Padfield 2007, ch. 5, control derivatives).
  TrimTarget t;
  const TrimResult& r = trim_80kt(&t);
  ASSERT_TRUE(r.converged) << r.message;
  DoubletSpec spec;
  spec.amplitude = 0.05;
  spec.width_s = 1.0;
  spec.start_s = 0.5;
  spec.duration_s = 6.0;
  spec.axis = Axis::longitudinal;
  DoubletResult d = fly_doublet(aw101_model(), r, t, spec);
  ASSERT_EQ(d.status, Status::ok);
  EXPECT_LT(first_peak(d, 1, 0.5, 1.5), -0.01);  // q < 0: nose down
  spec.axis = Axis::lateral;
  d = fly_doublet(aw101_model(), r, t, spec);
  ASSERT_EQ(d.status, Status::ok);
  EXPECT_GT(first_peak(d, 0, 0.5, 1.5), 0.02);  // p > 0: right roll
  spec.axis = Axis::pedal;
  d = fly_doublet(aw101_model(), r, t, spec);
  ASSERT_EQ(d.status, Status::ok);
  EXPECT_GT(first_peak(d, 2, 0.5, 1.5), 0.005);  // r > 0: nose right
  spec.axis = Axis::collective;
  d = fly_doublet(aw101_model(), r, t, spec);
  ASSERT_EQ(d.status, Status::ok);
  double climb_max = -1e9;
  for (const Sample& s : d.samples)
    if (s.time_s > 0.5 && s.time_s < 1.5) climb_max = std::max(climb_max, s.climb_mps);
  EXPECT_GT(climb_max, 0.5);  // climbs
  // No numerical instability: all doublets end with bounded rates.
  for (Axis a : {Axis::longitudinal, Axis::lateral, Axis::collective, Axis::pedal}) {
    spec.axis = a;
    d = fly_doublet(aw101_model(), r, t, spec);
    ASSERT_EQ(d.status, Status::ok) << to_string(a);
    EXPECT_LT(d.samples.back().rates_body_radps.norm(), 1.0) << to_string(a);
  }
}

}  // namespace
}  // namespace hsim::heli
