// models/vecmath: every kernel this CPU can run gives the same bits as the
// portable one (so campaign rows do not depend on the machine), for every
// array length's remainder, and the error is within SLEEF's documented
// 1.0 ULP bound against a long double reference.
#include "vecmath/vecmath.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace {

using hsim::vecmath::Isa;

constexpr Isa kAll[] = {Isa::kPortable, Isa::kSse2, Isa::kAvx, Isa::kAvx512};

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// Error of `v` in units in the last place of the double nearest to `ref`.
double ulps(double v, long double ref) {
  const double r = static_cast<double>(ref);
  const double ulp = std::nextafter(std::fabs(r), std::numeric_limits<double>::infinity()) - std::fabs(r);
  return static_cast<double>(std::fabs(static_cast<long double>(v) - ref) / ulp);
}

struct Inputs {
  std::vector<double> y, x, phase;
};

Inputs make_inputs(std::size_t n) {
  std::mt19937_64 g(20261213);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_real_distribution<double> decade(-6.0, 6.0);
  Inputs in;
  for (std::size_t i = 0; i < n; ++i) {
    // atan2: both signs, magnitudes 1e-6..1e6, the blade-element range (|u_p| << u_t) and reverse flow
    in.y.push_back(unit(g) * std::pow(10.0, decade(g)));
    in.x.push_back(unit(g) * std::pow(10.0, decade(g)));
    // sincos: rotor angles (|x| < 1) up to the wave phases of long runs (1e5 rad)
    in.phase.push_back(unit(g) * std::pow(10.0, decade(g) * 5.0 / 6.0));
  }
  // exact zeros and axes
  const double specials[][2] = {{0.0, 1.0},  {0.0, -1.0}, {-0.0, 1.0},  {1.0, 0.0},
                                {-1.0, 0.0}, {0.0, 0.0},  {1e-300, 1.0}};
  for (std::size_t i = 0; i < std::size(specials); ++i) {
    in.y[i] = specials[i][0];
    in.x[i] = specials[i][1];
    in.phase[i] = specials[i][0];
  }
  return in;
}

TEST(Vecmath, ActiveKernelsAreTheWidestSupported) {
  EXPECT_TRUE(hsim::vecmath::supported(Isa::kPortable));
  Isa widest = Isa::kPortable;
  for (const Isa isa : kAll)
    if (hsim::vecmath::supported(isa)) widest = isa;
  EXPECT_EQ(hsim::vecmath::active(), widest) << hsim::vecmath::to_string(hsim::vecmath::active());
#if defined(__x86_64__)
  EXPECT_TRUE(hsim::vecmath::supported(Isa::kSse2));
#endif
}

TEST(Vecmath, EveryKernelGivesThePortableBitsForEveryLength) {
  const Inputs in = make_inputs(4096);
  int compared = 0;
  for (const Isa isa : kAll) {
    if (!hsim::vecmath::supported(isa)) continue;
    // lengths 0..33 cover every remainder of 2, 4 and 8; then one long array
    for (std::size_t n = 0; n <= 34; ++n) {
      const std::size_t len = n == 34 ? in.y.size() : n;
      std::vector<double> ref(len + 1, 42.0), got(len + 1, 42.0), s_ref(len + 1, 42.0), c_ref(len + 1, 42.0),
          s_got(len + 1, 42.0), c_got(len + 1, 42.0);
      hsim::vecmath::atan2(Isa::kPortable, in.y.data(), in.x.data(), ref.data(), len);
      hsim::vecmath::atan2(isa, in.y.data(), in.x.data(), got.data(), len);
      hsim::vecmath::sincos(Isa::kPortable, in.phase.data(), s_ref.data(), c_ref.data(), len);
      hsim::vecmath::sincos(isa, in.phase.data(), s_got.data(), c_got.data(), len);
      for (std::size_t i = 0; i < len; ++i) {
        ASSERT_TRUE(same_bits(got[i], ref[i])) << hsim::vecmath::to_string(isa) << " atan2 n=" << len << " i=" << i;
        ASSERT_TRUE(same_bits(s_got[i], s_ref[i])) << hsim::vecmath::to_string(isa) << " sin n=" << len << " i=" << i;
        ASSERT_TRUE(same_bits(c_got[i], c_ref[i])) << hsim::vecmath::to_string(isa) << " cos n=" << len << " i=" << i;
      }
      // nothing written past the end
      EXPECT_EQ(got[len], 42.0);
      EXPECT_EQ(s_got[len], 42.0);
      EXPECT_EQ(c_got[len], 42.0);
      ++compared;
    }
  }
  EXPECT_GE(compared, 35);
}

TEST(Vecmath, WithinOneUlpOfALongDoubleReference) {
  const Inputs in = make_inputs(20000);
  const std::size_t n = in.y.size();
  std::vector<double> a(n), s(n), c(n);
  hsim::vecmath::atan2(in.y.data(), in.x.data(), a.data(), n);
  hsim::vecmath::sincos(in.phase.data(), s.data(), c.data(), n);
  double worst_a = 0.0, worst_s = 0.0, worst_c = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const long double ra = std::atan2(static_cast<long double>(in.y[i]), static_cast<long double>(in.x[i]));
    const long double rs = std::sin(static_cast<long double>(in.phase[i]));
    const long double rc = std::cos(static_cast<long double>(in.phase[i]));
    if (ra != 0.0L)
      worst_a = std::max(worst_a, ulps(a[i], ra));
    else
      EXPECT_EQ(a[i], 0.0) << i;
    if (rs != 0.0L) worst_s = std::max(worst_s, ulps(s[i], rs));
    worst_c = std::max(worst_c, ulps(c[i], rc));
  }
  ::testing::Test::RecordProperty(
      "worst_ulp", std::to_string(worst_a) + " " + std::to_string(worst_s) + " " + std::to_string(worst_c));
  EXPECT_LE(worst_a, 1.0);
  EXPECT_LE(worst_s, 1.0);
  EXPECT_LE(worst_c, 1.0);
  // the signs of zero follow C's atan2
  double zero_in[2] = {0.0, -0.0}, one[2] = {1.0, 1.0}, out[2];
  hsim::vecmath::atan2(zero_in, one, out, 2);
  EXPECT_FALSE(std::signbit(out[0]));
  EXPECT_TRUE(std::signbit(out[1]));
}

}  // namespace
