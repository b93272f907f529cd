#include <gtest/gtest.h>

#include "vil/twin/signal_plan.hpp"

using vil::twin::FixedTimeSignal;
using vil::twin::signal_timing_at;
using vil::twin::SignalPhase;

namespace {
FixedTimeSignal make_signal() {
  FixedTimeSignal s;
  s.green_s = 30;
  s.yellow_s = 3;
  s.red_s = 27;
  s.offset_s = 10;
  return s;
}
}  // namespace

TEST(SignalPlan, PhaseAndRemainingTimeFollowTheProgramme) {
  const auto s = make_signal();
  auto t = signal_timing_at(s, 10.0);
  EXPECT_EQ(t.phase, SignalPhase::kGreen);
  EXPECT_DOUBLE_EQ(t.remaining_s, 30.0);
  t = signal_timing_at(s, 41.5);
  EXPECT_EQ(t.phase, SignalPhase::kYellow);
  EXPECT_DOUBLE_EQ(t.remaining_s, 1.5);
  EXPECT_EQ(t.next[0].phase, SignalPhase::kRed);
  EXPECT_EQ(t.next[1].phase, SignalPhase::kGreen);
  t = signal_timing_at(s, 50.0);
  EXPECT_EQ(t.phase, SignalPhase::kRed);
  EXPECT_DOUBLE_EQ(t.remaining_s, 20.0);
}

TEST(SignalPlan, TimeBeforeTheOffsetWrapsIntoThePreviousCycle) {
  const auto s = make_signal();
  const auto t = signal_timing_at(s, 5.0);  // 5 s before green onset
  EXPECT_EQ(t.phase, SignalPhase::kRed);
  EXPECT_DOUBLE_EQ(t.remaining_s, 5.0);
}

TEST(SignalPlan, RemainingTimeDecreasesWithTimeWithinAPhase) {
  const auto s = make_signal();
  for (double t = 0.0; t < 200.0; t += 0.1) {
    const auto a = signal_timing_at(s, t);
    const auto b = signal_timing_at(s, t + 0.05);
    EXPECT_GT(a.remaining_s, 0.0);
    EXPECT_LE(a.remaining_s, 30.0 + 1e-9);
    if (a.phase == b.phase) {
      EXPECT_NEAR(a.remaining_s - b.remaining_s, 0.05, 1e-9);
    }
  }
}
