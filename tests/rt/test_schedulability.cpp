// Schedulability analysis against textbook task sets with known answers.
#include <gtest/gtest.h>

#include "rt/schedulability.hpp"

using hsim::rt::analyse;
using hsim::rt::AnalysisTask;

namespace {
// Times in abstract units (the analysis is unit-free); priority by order.
std::vector<AnalysisTask> set(std::initializer_list<std::pair<std::int64_t, std::int64_t>> ct) {
  std::vector<AnalysisTask> out;
  int prio = 100;
  int i = 0;
  for (auto [c, t] : ct) out.push_back({"t" + std::to_string(i++), t, t, c, prio--});
  return out;
}
}  // namespace

TEST(LiuLayland, BoundValues) {
  // n (2^(1/n) - 1): 1.0, 0.8284, 0.7798, 0.7568; limit ln 2 = 0.6931 (Liu & Layland 1973).
  EXPECT_DOUBLE_EQ(hsim::rt::liu_layland_bound(1), 1.0);
  EXPECT_NEAR(hsim::rt::liu_layland_bound(2), 0.828427, 1e-6);
  EXPECT_NEAR(hsim::rt::liu_layland_bound(3), 0.779763, 1e-6);
  EXPECT_NEAR(hsim::rt::liu_layland_bound(4), 0.756828, 1e-6);
  EXPECT_NEAR(hsim::rt::liu_layland_bound(100000), 0.693147, 1e-5);
}

TEST(ResponseTime, BurnsWellingsExample) {
  // Burns & Wellings, Real-Time Systems and Programming Languages, task set
  // a (T 7, C 3), b (T 12, C 3), c (T 20, C 5): U = 0.929 exceeds the LL bound
  // 0.780, yet RTA gives R = 3, 6, 20 and the set is schedulable.
  const auto rep = analyse(set({{3, 7}, {3, 12}, {5, 20}}));
  EXPECT_FALSE(rep.passes_liu_layland);
  EXPECT_TRUE(rep.schedulable);
  EXPECT_EQ(rep.tasks[0].response_ns, 3);
  EXPECT_EQ(rep.tasks[1].response_ns, 6);
  EXPECT_EQ(rep.tasks[2].response_ns, 20);
  EXPECT_NEAR(rep.utilisation, 3.0 / 7 + 3.0 / 12 + 5.0 / 20, 1e-12);
}

TEST(ResponseTime, HarmonicFullUtilisationIsSchedulable) {
  // Harmonic periods are schedulable up to U = 1: (C 1, T 2), (C 2, T 4): R2 = 4.
  const auto rep = analyse(set({{1, 2}, {2, 4}}));
  EXPECT_NEAR(rep.utilisation, 1.0, 1e-12);
  EXPECT_TRUE(rep.schedulable);
  EXPECT_EQ(rep.tasks[1].response_ns, 4);
}

TEST(ResponseTime, NonHarmonicFullUtilisationIsNot) {
  // (C 2, T 4), (C 5, T 10): U = 1.0; the low task's response iterates
  // 5 -> 9 -> 11 > 10: it misses its deadline.
  const auto rep = analyse(set({{2, 4}, {5, 10}}));
  EXPECT_FALSE(rep.schedulable);
  EXPECT_TRUE(rep.tasks[0].meets_deadline);
  EXPECT_FALSE(rep.tasks[1].meets_deadline);
  EXPECT_GT(rep.tasks[1].response_ns, 10);
  const std::string why = rep.explain();
  EXPECT_NE(why.find("NOT schedulable"), std::string::npos);
  EXPECT_NE(why.find("t1"), std::string::npos);
}

TEST(ResponseTime, LiuLaylandExampleUnderBound) {
  // Under the bound, RTA must agree: (1, 4), (1, 5), (1, 10): U = 0.55.
  const auto rep = analyse(set({{1, 4}, {1, 5}, {1, 10}}));
  EXPECT_TRUE(rep.passes_liu_layland);
  EXPECT_TRUE(rep.schedulable);
  EXPECT_EQ(rep.tasks[2].response_ns, 3);
}

TEST(ResponseTime, PrioritiesFromTableAreRateMonotonic) {
  constexpr hsim::rt::TaskSpec table[] = {
      {"slow", 8, 0, 300, hsim::rt::OverrunPolicy::kSkipToLatest},
      {"fast", 1, 0, 400, hsim::rt::OverrunPolicy::kRunLate},
  };
  const auto tasks = hsim::rt::analysis_tasks(table, 2'600'000);
  EXPECT_GT(tasks[1].priority, tasks[0].priority);
  const auto rep = analyse(tasks);
  EXPECT_EQ(rep.tasks[1].response_ns, 400'000);
  EXPECT_EQ(rep.tasks[0].response_ns, 700'000);
}
