// InputAgeStats: the input-age histogram the run report draws and quotes
// (10 us bins to 200 ms, overflow beyond), checked on hand-made ages.
#include <gtest/gtest.h>

#include <cstdint>

#include "hal/inceptors/inceptor_age.hpp"

namespace {
using hsim::hal::InputAgeStats;

TEST(InputAgeStats, BinsQuantilesAndOverflowOfKnownAges) {
  InputAgeStats a;
  // One age in each of the bins 0..99 (k x 10 us + 5 us).
  for (int k = 0; k < 100; ++k) a.add(k * 10'000 + 5'000);
  for (std::size_t k = 0; k < 100; ++k) EXPECT_EQ(a.bin(k), 1u) << k;
  EXPECT_EQ(a.bin(100), 0u);
  EXPECT_EQ(a.count(), 100u);
  // Quantile q: upper edge of the bin holding sample floor(q (n - 1)) + 1.
  EXPECT_EQ(a.quantile_ns(0.5), 500'000);   // the 50th sample is in bin 49
  EXPECT_EQ(a.quantile_ns(0.99), 990'000);  // the 99th in bin 98
  EXPECT_EQ(a.max_ns(), 995'000);
  EXPECT_DOUBLE_EQ(a.mean_ns(), 500'000.0);  // mean of k x 10 us + 5 us, k = 0..99
  // Beyond 200 ms: counted, not binned; a quantile there is INT64_MAX.
  a.add(300'000'000);
  EXPECT_EQ(a.overflow(), 1u);
  EXPECT_EQ(a.quantile_ns(1.0), INT64_MAX);
  EXPECT_EQ(a.max_ns(), 300'000'000);
  // A negative age (clock mismatch) is counted apart and binned at 0.
  a.add(-5);
  EXPECT_EQ(a.negative(), 1u);
  EXPECT_EQ(a.bin(0), 2u);
  EXPECT_EQ(a.bin(InputAgeStats::kBins), 0u);  // out of range reads 0
}

}  // namespace
