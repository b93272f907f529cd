#include <gtest/gtest.h>

#include "vil/core/periodic_schedule.hpp"
#include "vil/metrics/loop_timing.hpp"

using vil::core::PeriodicSchedule;
using vil::metrics::LoopTiming;

TEST(LoopTiming, PerfectLoopHasNoJitterAndNoMisses) {
  LoopTiming t(10'000'000);
  for (int i = 0; i < 100; ++i) {
    t.on_iteration(i * 10'000'000LL, i * 10'000'000LL);
  }
  EXPECT_EQ(t.iterations(), 100u);
  EXPECT_EQ(t.deadline_misses(), 0u);
  EXPECT_EQ(t.period_jitter().summary().max_ns, 0);
}

TEST(LoopTiming, LateStartIsJitterAndAWholePeriodLateIsAMiss) {
  LoopTiming t(10'000'000);
  t.on_iteration(0, 0);
  t.on_iteration(10'000'000, 12'000'000);  // 2 ms late
  t.on_iteration(20'000'000, 31'000'000);  // 11 ms late: missed
  EXPECT_EQ(t.deadline_misses(), 1u);
  EXPECT_NEAR(static_cast<double>(t.period_jitter().summary().max_ns), 9e6, 9e6 * 0.03);
  EXPECT_NEAR(static_cast<double>(t.start_lateness().summary().max_ns), 11e6, 11e6 * 0.03);
}

TEST(PeriodicSchedule, ADelayMovesEveryLaterPeriod) {
  PeriodicSchedule s(10, 0);
  s.mark_run(0);
  s.delay(3);
  EXPECT_FALSE(s.is_due(10));
  EXPECT_TRUE(s.is_due(13));
  EXPECT_EQ(s.mark_run(13), 0);
  EXPECT_EQ(s.next_due_ns(), 23);
}

TEST(PeriodicSchedule, RunsOnceAPeriodAndCountsSkippedPeriods) {
  PeriodicSchedule s(100, 0);
  EXPECT_TRUE(s.is_due(0));
  EXPECT_EQ(s.mark_run(0), 0);
  EXPECT_FALSE(s.is_due(99));
  EXPECT_TRUE(s.is_due(100));
  EXPECT_EQ(s.mark_run(350), 2);  // 100 was due; 200 and 300 skipped
  EXPECT_EQ(s.next_due_ns(), 400);
}

TEST(PeriodGrid, PeriodsStartOnTheNextMultipleOfTheGrid) {
  using vil::core::align_up_ns;
  EXPECT_EQ(align_up_ns(1'234'567, 10'000'000), 10'000'000);
  EXPECT_EQ(align_up_ns(20'000'000, 10'000'000), 20'000'000);  // already on the grid
  EXPECT_EQ(align_up_ns(20'000'001, 10'000'000), 30'000'000);
  EXPECT_EQ(align_up_ns(1'234'567, 0), 1'234'567);  // no grid: the start itself
}
