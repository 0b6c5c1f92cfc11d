// The test build's fault injection (tasks/test_faults.hpp): what a spec
// means, what is refused, and that a storm burns exactly its releases from
// its time on, after the task's own step.
#include <gtest/gtest.h>

#include "rt/time.hpp"
#include "tasks/test_faults.hpp"

namespace {
using hsim::tasks::TaskId;
using hsim::tasks::TestFaults;

TEST(TestFaults, SpecsAreParsedIntoTheirFaults) {
  TestFaults f;
  EXPECT_EQ(hsim::tasks::parse_test_fault("nan@12.5", f), "");
  EXPECT_DOUBLE_EQ(f.nan_at_s, 12.5);
  EXPECT_EQ(hsim::tasks::parse_test_fault("overrun@600:dynamics:5:4", f), "");
  EXPECT_EQ(hsim::tasks::parse_test_fault("overrun@30:visual:2:20.5", f), "");
  ASSERT_EQ(f.storm_count, 2u);
  EXPECT_EQ(f.storms[0].task, TaskId::kDynamics);
  EXPECT_DOUBLE_EQ(f.storms[0].at_s, 600.0);
  EXPECT_EQ(f.storms[0].releases, 5u);
  EXPECT_DOUBLE_EQ(f.storms[0].burn_ms, 4.0);
  EXPECT_EQ(f.storms[1].task, TaskId::kVisual);
  EXPECT_DOUBLE_EQ(f.storms[1].burn_ms, 20.5);
  EXPECT_TRUE(f.any());
}

TEST(TestFaults, BadSpecsAreRefusedWithTheReason) {
  TestFaults f;
  EXPECT_NE(hsim::tasks::parse_test_fault("nan", f).find("KIND@TIME"), std::string::npos);
  EXPECT_NE(hsim::tasks::parse_test_fault("nan@-1", f).find(">= 0"), std::string::npos);
  EXPECT_NE(hsim::tasks::parse_test_fault("nan@x", f).find("number"), std::string::npos);
  EXPECT_NE(hsim::tasks::parse_test_fault("fire@3", f).find("unknown fault 'fire'"), std::string::npos);
  EXPECT_NE(hsim::tasks::parse_test_fault("overrun@3:dynamics:5", f).find("overrun@T:TASK"), std::string::npos);
  EXPECT_NE(hsim::tasks::parse_test_fault("overrun@3:rotor:5:4", f).find("no task 'rotor'"), std::string::npos);
  EXPECT_NE(hsim::tasks::parse_test_fault("overrun@3:sas:0:4", f).find("RELEASES"), std::string::npos);
  EXPECT_NE(hsim::tasks::parse_test_fault("overrun@3:sas:2.5:4", f).find("RELEASES"), std::string::npos);
  EXPECT_NE(hsim::tasks::parse_test_fault("overrun@3:sas:2:0", f).find("MS"), std::string::npos);
  EXPECT_FALSE(f.any()) << "nothing refused is kept";
  for (int i = 0; i < 8; ++i) ASSERT_EQ(hsim::tasks::parse_test_fault("overrun@1:sas:1:1", f), "");
  EXPECT_NE(hsim::tasks::parse_test_fault("overrun@1:sas:1:1", f).find("at most 8"), std::string::npos);
}

struct Counting final : hsim::rt::Task {
  int steps = 0;
  void step(const hsim::rt::TickContext&) noexcept override { ++steps; }
};

TEST(TestFaults, AStormBurnsItsReleasesFromItsTimeAfterTheStep) {
  TestFaults f;
  ASSERT_EQ(hsim::tasks::parse_test_fault("overrun@0.01:sas:3:2", f), "");      // from tick 10 at dt = 1 ms
  ASSERT_EQ(hsim::tasks::parse_test_fault("overrun@0:dynamics:50:50", f), "");  // another task's: not this one's
  Counting inner;
  hsim::tasks::StormTask storm(inner, TaskId::kSas, f);
  int burnt = 0;
  for (std::uint64_t tick = 0; tick < 20; ++tick) {
    hsim::rt::TickContext ctx;
    ctx.tick = tick;
    ctx.dt_s = 0.001;
    const hsim::rt::Nanos c0 = hsim::rt::thread_cpu_now();
    storm.step(ctx);
    const hsim::rt::Nanos used = hsim::rt::thread_cpu_now() - c0;
    const bool in_storm = tick >= 10 && tick < 13;
    if (in_storm) {
      EXPECT_GE(used, 2'000'000) << "tick " << tick << " burns 2 ms";
      ++burnt;
    } else {
      EXPECT_LT(used, 1'000'000) << "tick " << tick << " burns nothing";
    }
  }
  EXPECT_EQ(burnt, 3);
  EXPECT_EQ(inner.steps, 20) << "the task itself runs every release";
}

}  // namespace
