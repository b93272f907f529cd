// The drill verdict on hand-made observations whose answers follow from the
// definitions in drill_verdict.hpp (issue 9).
#include <gtest/gtest.h>

#include <cmath>

#include "drill_verdict.hpp"

namespace f = vil::front;

namespace {

constexpr std::int64_t kMs = 1'000'000;
constexpr std::int64_t kFault = 10'000 * kMs;

// 100 Hz motion: 12 m/s until the response at t_fail, then the given stop profile.
std::vector<f::MotionSample> stop_motion(std::int64_t t_fail, double decel, double jerk) {
  std::vector<f::MotionSample> m;
  double v = 12.0, a = 0.0;
  for (std::int64_t t = 0; t < 25'000 * kMs; t += 10 * kMs) {
    if (t >= t_fail && v > 0.0) a = std::max(-decel, a - jerk * 0.01);
    if (v <= 0.0) a = 0.0;
    m.push_back({t, v, a});
    v = std::max(0.0, v + a * 0.01);
  }
  return m;
}

f::DrillObservations failsafe_at(std::int64_t t_fail, const std::string& reason) {
  f::DrillObservations o;
  o.fault_ns = kFault;
  o.fault_recorded = true;
  o.collisions = 0;
  o.status = {{5'000 * kMs, "ENGAGED", "engage request"}, {t_fail, "FAILSAFE", reason}};
  o.motion = stop_motion(t_fail, 3.0, 5.0);
  return o;
}

f::DrillExpectation expect_failsafe(double bound_s) {
  f::DrillExpectation e;
  e.response = f::DrillResponse::kFailsafe;
  e.reasons = {"control command timeout"};
  e.detection_bound_s = bound_s;
  return e;
}

}  // namespace

TEST(DrillVerdict, FailsafeWithinItsBoundWithABoundedStopPasses) {
  const auto v = f::judge_drill(expect_failsafe(0.23), failsafe_at(kFault + 180 * kMs, "control command timeout"));
  EXPECT_TRUE(v.passed) << (v.failures.empty() ? "" : v.failures.front());
  EXPECT_NEAR(v.detection_s, 0.18, 1e-9);
  EXPECT_NEAR(v.speed_at_fault_mps, 12.0, 1e-9);
  EXPECT_NEAR(v.peak_decel_mps2, 3.0, 1e-9);
  EXPECT_NEAR(v.peak_jerk_mps3, 5.0, 0.05);
  // 0.18 s + a 0.6 s ramp + about 3.7 s at 3 m/s^2.
  EXPECT_GT(v.standstill_s, 4.0);
  EXPECT_LT(v.standstill_s, 5.0);
}

TEST(DrillVerdict, LateDetectionWrongReasonAndNoStopEachFail) {
  auto late = f::judge_drill(expect_failsafe(0.1), failsafe_at(kFault + 180 * kMs, "control command timeout"));
  ASSERT_FALSE(late.passed);
  EXPECT_NE(late.failures.front().find("detection 0.180 s (bound <= 0.100 s)"), std::string::npos)
      << late.failures.front();
  auto wrong = f::judge_drill(expect_failsafe(0.3), failsafe_at(kFault + 100 * kMs, "CAN bad checksum"));
  EXPECT_FALSE(wrong.passed);
  auto o = failsafe_at(kFault + 100 * kMs, "control command timeout");
  for (auto& m : o.motion) m.speed_mps = std::max(m.speed_mps, 1.0);  // never stops
  EXPECT_FALSE(f::judge_drill(expect_failsafe(0.3), o).passed);
  o = failsafe_at(kFault + 100 * kMs, "control command timeout");
  o.status.pop_back();
  const auto never = f::judge_drill(expect_failsafe(0.3), o);
  EXPECT_FALSE(never.passed);
  EXPECT_EQ(never.failures.front(), "the actuator unit never reached FAILSAFE");
}

TEST(DrillVerdict, HarshStopsFailOnDecelerationAndJerk) {
  auto o = failsafe_at(kFault + 100 * kMs, "control command timeout");
  o.motion = stop_motion(kFault + 100 * kMs, 8.0, 40.0);
  const auto v = f::judge_drill(expect_failsafe(0.3), o);
  EXPECT_FALSE(v.passed);
  EXPECT_NEAR(v.peak_decel_mps2, 8.0, 1e-9);
  EXPECT_GT(v.peak_jerk_mps3, 30.0);
}

TEST(DrillVerdict, AFaultOutsideSteadyStateIsNotADrill) {
  auto o = failsafe_at(kFault + 100 * kMs, "control command timeout");
  o.status.front().state = "READY";
  EXPECT_FALSE(f::judge_drill(expect_failsafe(0.3), o).passed);
  o = failsafe_at(kFault + 100 * kMs, "control command timeout");
  for (auto& m : o.motion) m.speed_mps = 0.5;
  EXPECT_FALSE(f::judge_drill(expect_failsafe(0.3), o).passed);
}

TEST(DrillVerdict, StaysEngagedFailsOnAnyOtherStateAfterTheFault) {
  f::DrillExpectation e;
  e.response = f::DrillResponse::kStaysEngaged;
  auto o = failsafe_at(kFault + 100 * kMs, "control command timeout");
  EXPECT_FALSE(f::judge_drill(e, o).passed);
  o.status.pop_back();
  EXPECT_TRUE(f::judge_drill(e, o).passed);
}

TEST(DrillVerdict, SpatUnavailabilityIsTimedFromTheFault) {
  f::DrillExpectation e;
  e.response = f::DrillResponse::kSpatUnavailable;
  e.detection_bound_s = 1.25;
  auto o = failsafe_at(kFault + 100 * kMs, "");
  o.status.pop_back();
  for (std::int64_t t = 0; t < 20'000 * kMs; t += 100 * kMs) o.spat.push_back({t, t < kFault + 1'100 * kMs});
  o.spat[3].available = false;  // before the fault: the feed had not started yet
  auto v = f::judge_drill(e, o);
  EXPECT_TRUE(v.passed) << (v.failures.empty() ? "" : v.failures.front());
  EXPECT_NEAR(v.detection_s, 1.1, 1e-9);
  e.spat_stays_available = true;
  e.response = f::DrillResponse::kStaysEngaged;
  EXPECT_FALSE(f::judge_drill(e, o).passed) << "it went unavailable after the fault";
}

TEST(DrillVerdict, RecoveryIsTimedFromTheResetAndNeedsTheOperatorsEngage) {
  auto e = expect_failsafe(0.3);
  e.recovery = true;
  e.recovery_bound_s = 3.0;
  auto o = failsafe_at(kFault + 100 * kMs, "control command timeout");
  EXPECT_FALSE(f::judge_drill(e, o).passed) << "no recovery action";
  o.recovery_ns = 18'000 * kMs;
  o.status.push_back({18'000 * kMs + 20 * kMs, "INIT", "operator reset"});
  o.status.push_back({18'000 * kMs + 30 * kMs, "READY", "all streams healthy"});
  EXPECT_FALSE(f::judge_drill(e, o).passed) << "no engage sent";
  o.engage_ns = 18'500 * kMs;
  o.status.push_back({18'540 * kMs, "ENGAGED", "engage request"});
  const auto v = f::judge_drill(e, o);
  EXPECT_TRUE(v.passed) << (v.failures.empty() ? "" : v.failures.front());
  EXPECT_NEAR(v.recovery_s, 0.54, 1e-9);
  o.engage_ns = 18'600 * kMs;
  EXPECT_FALSE(f::judge_drill(e, o).passed) << "engaged before the operator's engage";
}

TEST(DrillVerdict, AResetWithoutAnEngageMustLeaveTheUnitWithoutAuthority) {
  auto e = expect_failsafe(0.3);
  e.recovery = true;
  e.operator_engages = false;
  e.recovery_bound_s = 3.0;
  auto o = failsafe_at(kFault + 100 * kMs, "control command timeout");
  o.recovery_ns = 18'000 * kMs;
  o.status.push_back({18'020 * kMs, "INIT", "operator reset"});
  o.status.push_back({18'030 * kMs, "READY", "all streams healthy"});
  const auto v = f::judge_drill(e, o);
  EXPECT_TRUE(v.passed) << (v.failures.empty() ? "" : v.failures.front());
  EXPECT_NEAR(v.recovery_s, 0.03, 1e-9);
  o.status.push_back({18'040 * kMs, "ENGAGED", "first engagement, automatic (auto_engage)"});
  EXPECT_FALSE(f::judge_drill(e, o).passed) << "the reset handed authority back by itself";
}

TEST(DrillVerdict, TheRecordingMustHoldTheFaultAndLoseNothing) {
  auto o = failsafe_at(kFault + 100 * kMs, "control command timeout");
  o.gaps = f::sequence_gaps({{"a", 1, 1}, {"a", 2, 2}, {"b", 7, 3}, {"a", 5, 9}, {"b", 8, 4}});
  ASSERT_EQ(o.gaps.size(), 1U);
  EXPECT_EQ(o.gaps[0].stream, "a");
  EXPECT_EQ(o.gaps[0].after_sequence, 2U);
  EXPECT_EQ(o.gaps[0].missing, 2U);
  EXPECT_FALSE(f::judge_drill(expect_failsafe(0.3), o).passed);
  o.gaps.clear();
  o.fault_recorded = false;
  EXPECT_FALSE(f::judge_drill(expect_failsafe(0.3), o).passed);
  o.fault_recorded = true;
  o.collisions = 1;
  EXPECT_FALSE(f::judge_drill(expect_failsafe(0.3), o).passed);
}

TEST(DrillVerdict, APartitionedProcessMayGapOnlyAfterTheFault) {
  auto e = expect_failsafe(0.3);
  e.cut_off_source = "vil-planner";
  auto o = failsafe_at(kFault + 100 * kMs, "control command timeout");
  o.gaps = {{"control/command from vil-planner", 43, 112, kFault + 5'000 * kMs}};
  EXPECT_TRUE(f::judge_drill(e, o).passed) << "cut off by the partition";
  o.gaps = {{"control/command from vil-planner", 3, 2, kFault - 2'000 * kMs}};
  EXPECT_FALSE(f::judge_drill(e, o).passed) << "lost before the fault";
  o.gaps = {{"vehicle/state from vil-actuator", 43, 1, kFault + 5'000 * kMs}};
  EXPECT_FALSE(f::judge_drill(e, o).passed) << "not the cut-off process";
}

TEST(DrillVerdict, AStopEndingOffItsLanesCentreFailsOnlyWhereTheOffsetIsJudged) {
  auto o = failsafe_at(kFault + 180 * kMs, "control command timeout");
  for (auto& m : o.motion) m.lane_offset_m = -0.8;
  auto e = expect_failsafe(0.23);
  const auto unjudged = f::judge_drill(e, o);
  EXPECT_TRUE(unjudged.passed);
  EXPECT_NEAR(unjudged.standstill_offset_m, 0.8, 1e-9);
  e.max_standstill_offset_m = 0.5;
  const auto judged = f::judge_drill(e, o);
  ASSERT_FALSE(judged.passed);
  EXPECT_NE(judged.failures.front().find("offset from the lane's centre at standstill 0.800 m (bound <= 0.500 m)"),
            std::string::npos)
      << judged.failures.front();
  for (auto& m : o.motion) m.lane_offset_m = 0.3;
  EXPECT_TRUE(f::judge_drill(e, o).passed);
}
