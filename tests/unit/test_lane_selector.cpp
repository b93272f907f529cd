#include <gtest/gtest.h>

#include <cmath>

#include "vil/planner/lane_selector.hpp"

using namespace vil::planner;

namespace {

const LaneSelectorParams kParams{};

// The shared-lane rules on (they are off by default).
LaneSelectorParams shared_lane_rules() {
  LaneSelectorParams p;
  p.blocked_queue_rule = true;
  p.left_turner_blocks = true;
  return p;
}
const LaneSelectorParams kShared = shared_lane_rules();

LaneSelectorParams keep_right_rule() {
  LaneSelectorParams p;
  p.keep_right = true;
  return p;
}
const LaneSelectorParams kKeepRight = keep_right_rule();

// The paper's closed form, written independently of the implementation.
double paper_arrival(double s_tl, double v, double s_front, double v_front) {
  const double t_catch = s_front / (v - v_front);
  return t_catch + (s_tl * (v - v_front) - v * s_front) / ((v - v_front) * v_front);
}

LaneObservation lane(int index, LightPhase phase, double remaining_s, double stop_line_s_m,
                     std::optional<FrontVehicle> front = std::nullopt) {
  LaneObservation l;
  l.lane_index = index;
  l.phase = phase;
  l.remaining_s = remaining_s;
  l.stop_line_s_m = stop_line_s_m;
  l.front = front;
  return l;
}

LaneSelectorInput ego_at(double s, double v, int current_lane, std::vector<LaneObservation> lanes) {
  return LaneSelectorInput{s, v, current_lane, std::move(lanes)};
}

}  // namespace

TEST(ArrivalTime, FreeRoadIsDistanceOverSpeed) {
  ArrivalCase c;
  EXPECT_DOUBLE_EQ(estimate_arrival_time_s(200, 10, std::nullopt, kParams, &c), 20.0);
  EXPECT_EQ(c, ArrivalCase::kFreeRoad);
}

TEST(ArrivalTime, FasterFrontVehicleDoesNotDelayTheEgo) {
  ArrivalCase c;
  EXPECT_DOUBLE_EQ(estimate_arrival_time_s(200, 10, FrontVehicle{30, 12}, kParams, &c), 20.0);
  EXPECT_EQ(c, ArrivalCase::kFrontNotSlower);
}

TEST(ArrivalTime, SlowerFrontVehicleFarAheadIsNotCaughtBeforeTheLight) {
  ArrivalCase c;
  // Catch-up after 150/(10-8) = 75 s, far beyond the light at 20 s.
  EXPECT_DOUBLE_EQ(estimate_arrival_time_s(200, 10, FrontVehicle{150, 8}, kParams, &c), 20.0);
  EXPECT_EQ(c, ArrivalCase::kReachesLightFirst);
}

TEST(ArrivalTime, CatchUpMatchesThePapersClosedForm) {
  for (double s_tl : {120.0, 250.0, 400.0}) {
    for (double v : {8.0, 12.0, 15.0}) {
      for (double gap : {10.0, 30.0}) {
        for (double vf : {2.0, 5.0, 7.0}) {
          ArrivalCase c;
          const double t = estimate_arrival_time_s(s_tl, v, FrontVehicle{gap, vf}, kParams, &c);
          if (v * gap / (v - vf) >= s_tl) {
            continue;
          }
          EXPECT_EQ(c, ArrivalCase::kCatchesUp);
          EXPECT_NEAR(t, paper_arrival(s_tl, v, gap, vf), 1e-9);
          // Cross-check by kinematics: catch-up point, then the front vehicle's speed.
          const double t_c = gap / (v - vf);
          EXPECT_NEAR(t, t_c + (s_tl - v * t_c) / vf, 1e-9);
        }
      }
    }
  }
}

TEST(ArrivalTime, StandingEgoArrivesAfterTheStartUpLostTimeAndAcceleration) {
  ArrivalCase c;
  // 2 s lost time, then 1.5 m/s^2 over 75 m: sqrt(2 * 75 / 1.5) = 10 s.
  EXPECT_NEAR(estimate_arrival_time_s(75, 0.0, std::nullopt, kParams, &c), 12.0, 1e-9);
  EXPECT_EQ(c, ArrivalCase::kEgoStanding);
}

struct PhaseCase {
  LightPhase phase;
  double remaining_s;
  CPass expected;  // ego arrives in 20 s (200 m at 10 m/s)
};

class CPassRule : public ::testing::TestWithParam<PhaseCase> {};

TEST_P(CPassRule, FollowsThePhaseRemainingTimeAndArrival) {
  const auto p = GetParam();
  const auto in = ego_at(0, 10, 0, {lane(0, p.phase, p.remaining_s, 200)});
  EXPECT_EQ(assess_lane(in, in.lanes[0], kParams).c_pass, p.expected);
}

INSTANTIATE_TEST_SUITE_P(PaperRules, CPassRule,
                         ::testing::Values(PhaseCase{LightPhase::kGreen, 25, CPass::kPass},  // green outlasts arrival
                                           PhaseCase{LightPhase::kGreen, 15, CPass::kNonPass},  // turns before arrival
                                           PhaseCase{LightPhase::kRed, 25, CPass::kNonPass},    // still red on arrival
                                           PhaseCase{LightPhase::kRed, 15, CPass::kPass},       // green before arrival
                                           PhaseCase{LightPhase::kRed, 20, CPass::kPass},       // T_tl == arrival
                                           PhaseCase{LightPhase::kYellow, 100, CPass::kNonPass},  // conservative
                                           PhaseCase{LightPhase::kYellow, 1, CPass::kNonPass},
                                           PhaseCase{LightPhase::kUnknown, 100, CPass::kNonPass}));

TEST(CPassRule, SlowFrontVehicleTurnsAGreenPassIntoNonPass) {
  // Free road: 20 s < 25 s green -> PASS. Behind a 5 m/s car 20 m ahead: catches
  // up at 4 s, then 160 m at 5 m/s -> 36 s > 25 s -> NONPASS.
  auto in = ego_at(0, 10, 0, {lane(0, LightPhase::kGreen, 25, 200, FrontVehicle{20, 5})});
  const auto a = assess_lane(in, in.lanes[0], kParams);
  EXPECT_EQ(a.arrival_case, ArrivalCase::kCatchesUp);
  EXPECT_NEAR(a.arrival_time_s, 36.0, 1e-9);
  EXPECT_EQ(a.c_pass, CPass::kNonPass);
}

TEST(CPassRule, FrontVehicleBeyondTheStopLineIsIgnored) {
  auto in = ego_at(0, 10, 0, {lane(0, LightPhase::kGreen, 25, 200, FrontVehicle{230, 1})});
  EXPECT_EQ(assess_lane(in, in.lanes[0], kParams).arrival_case, ArrivalCase::kFreeRoad);
}

TEST(CPassRule, StandingEgoAtTheStopLinePassesOnlyWhenGreenOutlastsItsStartUp) {
  // At the stop line: arrival = 2 s lost time + sqrt(2 * 1.5 / 1.5) = 3.41 s.
  auto red_long = ego_at(0, 0, 0, {lane(0, LightPhase::kRed, 30, 1.5)});
  EXPECT_EQ(assess_lane(red_long, red_long.lanes[0], kParams).c_pass, CPass::kNonPass);
  auto red_ending = ego_at(0, 0, 0, {lane(0, LightPhase::kRed, 2, 1.5)});
  EXPECT_EQ(assess_lane(red_ending, red_ending.lanes[0], kParams).c_pass, CPass::kPass);
  auto green = ego_at(0, 0, 0, {lane(0, LightPhase::kGreen, 20, 1.5)});
  EXPECT_EQ(assess_lane(green, green.lanes[0], kParams).c_pass, CPass::kPass);
  auto green_ending = ego_at(0, 0, 0, {lane(0, LightPhase::kGreen, 3, 1.5)});
  EXPECT_EQ(assess_lane(green_ending, green_ending.lanes[0], kParams).c_pass, CPass::kNonPass);
}

TEST(QueueRule, StandingQueueAtRedIsNonPassWhenTheEgoReachesItBeforeItMoves) {
  // Red for 10 s more; a car stands 100 m ahead, 20 m before the stop line
  // (3 queued). The queue tail moves at 10 + 2 + 3 * 2 = 18 s; the ego reaches
  // it at 10 s: it would have to stop. A literal reading of the paper (infinite
  // arrival behind a standing car, RED -> PASS) would say PASS here.
  auto in = ego_at(0, 10, 0, {lane(0, LightPhase::kRed, 10, 120, FrontVehicle{100, 0})});
  const auto a = assess_lane(in, in.lanes[0], kParams);
  EXPECT_EQ(a.arrival_case, ArrivalCase::kQueue);
  EXPECT_EQ(a.c_pass, CPass::kNonPass);
}

TEST(QueueRule, QueueThatDischargesBeforeTheEgoArrivesIsPass) {
  // Red for 2 s; one car standing 5 m before the stop line, 295 m ahead: tail
  // moves at 2 + 2 + 1 * 2 = 6 s, the ego reaches it at 29.5 s.
  auto in = ego_at(0, 10, 0, {lane(0, LightPhase::kRed, 2, 300, FrontVehicle{295, 0})});
  EXPECT_EQ(assess_lane(in, in.lanes[0], kParams).c_pass, CPass::kPass);
}

TEST(QueueRule, QueueAtGreenThatCannotClearInTimeIsNonPass) {
  auto in = ego_at(0, 10, 0, {lane(0, LightPhase::kGreen, 8, 60, FrontVehicle{30, 0})});
  EXPECT_EQ(assess_lane(in, in.lanes[0], kParams).c_pass, CPass::kNonPass);
}

TEST(TargetLane, OnlyOnePassingLaneIsChosen) {
  auto in = ego_at(0, 10, 0,
                   {lane(0, LightPhase::kGreen, 25, 200, FrontVehicle{20, 5}), lane(1, LightPhase::kGreen, 25, 200)});
  const auto d = select_lane(in, kParams);
  EXPECT_EQ(d.rule, TargetRule::kOnlyOnePass);
  EXPECT_EQ(d.target_lane, 1);
  EXPECT_TRUE(d.lane_change);
  EXPECT_EQ(d.c_pass, CPass::kPass);
  ASSERT_EQ(d.lanes.size(), 2u);
}

TEST(TargetLane, NoPassingLaneKeepsTheCurrentLane) {
  auto in = ego_at(0, 10, 1, {lane(0, LightPhase::kRed, 30, 200), lane(1, LightPhase::kYellow, 2, 200)});
  const auto d = select_lane(in, kParams);
  EXPECT_EQ(d.rule, TargetRule::kNonePassKeep);
  EXPECT_EQ(d.target_lane, 1);
  EXPECT_FALSE(d.lane_change);
  EXPECT_EQ(d.c_pass, CPass::kNonPass);
}

TEST(TargetLane, AllPassingTakesTheLeastArrivalTime) {
  auto in = ego_at(0, 10, 0,
                   {lane(0, LightPhase::kGreen, 60, 200, FrontVehicle{20, 8}), lane(1, LightPhase::kGreen, 60, 200)});
  const auto d = select_lane(in, kParams);
  EXPECT_EQ(d.rule, TargetRule::kAllPassLeastArrival);
  EXPECT_EQ(d.target_lane, 1);
  EXPECT_LT(d.lanes[1].arrival_time_s, d.lanes[0].arrival_time_s);
}

TEST(TargetLane, AllPassingWithEqualArrivalKeepsTheCurrentLane) {
  auto in = ego_at(0, 10, 1, {lane(0, LightPhase::kGreen, 60, 200), lane(1, LightPhase::kGreen, 60, 200)});
  const auto d = select_lane(in, kParams);
  EXPECT_EQ(d.target_lane, 1);
  EXPECT_FALSE(d.lane_change);
}

TEST(TargetLane, ThreeLanesOnePassing) {
  auto in = ego_at(0, 10, 0,
                   {lane(0, LightPhase::kGreen, 25, 200, FrontVehicle{20, 5}),
                    lane(1, LightPhase::kGreen, 25, 200, FrontVehicle{40, 4}), lane(2, LightPhase::kGreen, 25, 200)});
  const auto d = select_lane(in, kParams);
  EXPECT_EQ(d.rule, TargetRule::kOnlyOnePass);
  EXPECT_EQ(d.target_lane, 2);
}

TEST(TargetLane, ThreeLanesTwoPassingTakesTheFasterOfThem) {
  auto in = ego_at(0, 10, 0,
                   {lane(0, LightPhase::kGreen, 25, 200, FrontVehicle{20, 5}),
                    lane(1, LightPhase::kGreen, 25, 200, FrontVehicle{10, 9}), lane(2, LightPhase::kGreen, 25, 200)});
  const auto d = select_lane(in, kParams);
  EXPECT_EQ(d.rule, TargetRule::kSomePassLeastArrival);
  EXPECT_EQ(d.target_lane, 2);
  EXPECT_EQ(d.lanes[1].c_pass, CPass::kPass);
}

TEST(TargetLane, ThreeLanesAllPassAndNonePass) {
  auto all = ego_at(0, 10, 1,
                    {lane(0, LightPhase::kRed, 5, 200), lane(1, LightPhase::kRed, 5, 200),
                     lane(2, LightPhase::kRed, 5, 200, FrontVehicle{50, 12})});
  EXPECT_EQ(select_lane(all, kParams).rule, TargetRule::kAllPassLeastArrival);
  EXPECT_EQ(select_lane(all, kParams).target_lane, 1);
  auto none = ego_at(
      0, 10, 2,
      {lane(0, LightPhase::kRed, 50, 200), lane(1, LightPhase::kYellow, 2, 200), lane(2, LightPhase::kGreen, 5, 200)});
  EXPECT_EQ(select_lane(none, kParams).rule, TargetRule::kNonePassKeep);
  EXPECT_EQ(select_lane(none, kParams).target_lane, 2);
}

TEST(TargetLane, RedQueueInTheCurrentLaneSendsTheEgoToTheFreeLane) {
  // The case the paper leaves open: a queue ahead in the current lane at red.
  auto in =
      ego_at(0, 10, 0, {lane(0, LightPhase::kRed, 12, 150, FrontVehicle{120, 0}), lane(1, LightPhase::kRed, 12, 150)});
  const auto d = select_lane(in, kParams);
  EXPECT_EQ(d.lanes[0].c_pass, CPass::kNonPass);
  EXPECT_EQ(d.lanes[1].c_pass, CPass::kPass);
  EXPECT_EQ(d.target_lane, 1);
}

namespace {

// Green at a stop line 100 m ahead; lane 1's queue head stands `head_gap_m`
// before the line (speed `head_speed_mps`); the green is `elapsed_s` old.
LaneSelectorInput green_with_head(double head_gap_m, double head_speed_mps, double elapsed_s) {
  auto l0 = lane(0, LightPhase::kGreen, 25, 100);
  auto l1 = lane(1, LightPhase::kGreen, 25, 100, FrontVehicle{60, head_speed_mps});
  l1.queue_head = FrontVehicle{100 - head_gap_m, head_speed_mps};
  l0.green_elapsed_s = l1.green_elapsed_s = elapsed_s;
  return ego_at(0, 10, 1, {l0, l1});
}

}  // namespace

TEST(BlockedQueueRule, AHeadStillStandingAtTheStopLineAfterLostTimeAndHeadwayBlocksTheLane) {
  // 2 s lost time + 2 s headway: at 5 s the head should be moving.
  const auto d = select_lane(green_with_head(3.0, 0.0, 5.0), kShared);
  EXPECT_EQ(d.lanes[1].arrival_case, ArrivalCase::kBlockedQueue);
  EXPECT_EQ(d.lanes[1].c_pass, CPass::kNonPass);
  EXPECT_FALSE(std::isfinite(d.lanes[1].arrival_time_s));
  EXPECT_EQ(d.lanes[0].c_pass, CPass::kPass);
  EXPECT_EQ(d.rule, TargetRule::kOnlyOnePass);
  EXPECT_EQ(d.target_lane, 0);
  EXPECT_TRUE(d.lane_change);
}

TEST(BlockedQueueRule, AYoungGreenIsTheStartUpNotABlock) {
  const auto a = assess_lane(green_with_head(3.0, 0.0, 3.9), green_with_head(3.0, 0.0, 3.9).lanes[1], kShared);
  EXPECT_NE(a.arrival_case, ArrivalCase::kBlockedQueue);
}

TEST(BlockedQueueRule, AHeadAwayFromTheStopLineOrMovingIsNoBlock) {
  for (const auto& in : {green_with_head(30.0, 0.0, 10.0), green_with_head(3.0, 2.0, 10.0)}) {
    const auto a = assess_lane(in, in.lanes[1], kShared);
    EXPECT_NE(a.arrival_case, ArrivalCase::kBlockedQueue);
  }
}

TEST(BlockedQueueRule, AtRedAStandingHeadIsTheOrdinaryQueue) {
  auto in = green_with_head(3.0, 0.0, 10.0);
  in.lanes[1].phase = LightPhase::kRed;
  in.lanes[1].green_elapsed_s = 0.0;
  const auto a = assess_lane(in, in.lanes[1], kShared);
  EXPECT_EQ(a.arrival_case, ArrivalCase::kQueue);
}

TEST(LeftTurnerRule, AVehicleAheadSignallingLeftMakesItsLaneNonPassAtEveryPhase) {
  for (const auto phase : {LightPhase::kGreen, LightPhase::kRed}) {
    const double remaining_s = phase == LightPhase::kGreen ? 25.0 : 5.0;  // lane 0 passes: green at arrival
    auto l0 = lane(0, phase, remaining_s, 100);
    auto l1 = lane(1, phase, remaining_s, 100, FrontVehicle{40, 8});
    l1.left_turner = FrontVehicle{40, 8};
    const auto d = select_lane(ego_at(0, 10, 1, {l0, l1}), kShared);
    EXPECT_EQ(d.lanes[1].arrival_case, ArrivalCase::kBehindLeftTurner);
    EXPECT_EQ(d.lanes[1].c_pass, CPass::kNonPass);
    EXPECT_EQ(d.lanes[0].c_pass, CPass::kPass) << "phase " << static_cast<int>(phase);
    EXPECT_EQ(d.target_lane, 0);
  }
}

TEST(LeftTurnerRule, ATurnerBeyondTheLineOrBehindTheEgoOrTheRuleOffChangesNothing) {
  auto l1 = lane(1, LightPhase::kGreen, 25, 100);
  LaneSelectorParams off = kShared;
  off.left_turner_blocks = false;
  for (const auto& [turner_s, params] : {std::pair{105.0, kShared}, std::pair{-10.0, kShared}, std::pair{40.0, off}}) {
    l1.left_turner = FrontVehicle{turner_s, 8};
    const auto a = assess_lane(ego_at(0, 10, 1, {l1}), l1, params);
    EXPECT_EQ(a.arrival_case, ArrivalCase::kFreeRoad) << turner_s;
    EXPECT_EQ(a.c_pass, CPass::kPass) << turner_s;
  }
}

TEST(LeftTurnerRule, WhenNoLanePassesTheEgoLeavesABlockedLaneForOneThatIsNot) {
  // Red for 40 s more: nothing passes. Lane 1 waits behind a left-turner.
  auto l0 = lane(0, LightPhase::kRed, 40, 100);
  auto l1 = lane(1, LightPhase::kRed, 40, 100);
  l1.left_turner = FrontVehicle{80, 0};
  const auto d = select_lane(ego_at(0, 10, 1, {l0, l1}), kShared);
  EXPECT_EQ(d.lanes[0].c_pass, CPass::kNonPass);
  EXPECT_EQ(d.rule, TargetRule::kNonePassLeaveBlocked);
  EXPECT_EQ(d.target_lane, 0);
  EXPECT_TRUE(d.lane_change);
  // Both blocked, or the blocked lane not the ego's: the paper's keep.
  auto l0_blocked = l0;
  l0_blocked.left_turner = FrontVehicle{70, 0};
  EXPECT_EQ(select_lane(ego_at(0, 10, 1, {l0_blocked, l1}), kShared).rule, TargetRule::kNonePassKeep);
  const auto from_free = select_lane(ego_at(0, 10, 0, {l0, l1}), kShared);
  EXPECT_EQ(from_free.rule, TargetRule::kNonePassKeep);
  EXPECT_EQ(from_free.target_lane, 0);
}

TEST(TargetLane, AnotherPassingLaneMustArriveTheChangeMarginEarlier) {
  // Lane 0 (the ego's) arrives 5/3 s later than lane 1: 21.7 s against 20 s.
  auto in = ego_at(0, 10, 0,
                   {lane(0, LightPhase::kGreen, 60, 200, FrontVehicle{5, 9}), lane(1, LightPhase::kGreen, 60, 200)});
  LaneSelectorParams with_margin = kParams;
  with_margin.lane_change_margin_s = 2.0;
  const auto d = select_lane(in, with_margin);
  ASSERT_NEAR(d.lanes[0].arrival_time_s - d.lanes[1].arrival_time_s, 5.0 / 3.0, 1e-9);
  EXPECT_EQ(d.target_lane, 0);
  EXPECT_FALSE(d.lane_change);
  EXPECT_EQ(select_lane(in, kParams).target_lane, 1) << "the default is the paper's least arrival";
}

TEST(LeftTurnerRule, TheSharedLaneRulesAreOffByDefault) {
  auto in = green_with_head(3.0, 0.0, 10.0);
  in.lanes[1].left_turner = FrontVehicle{60, 0};
  const auto a = assess_lane(in, in.lanes[1], kParams);
  EXPECT_NE(a.arrival_case, ArrivalCase::kBehindLeftTurner);
  EXPECT_NE(a.arrival_case, ArrivalCase::kBlockedQueue);
}

TEST(TargetLane, KeepRightTakesTheRightmostOfLanesArrivingEquallySoon) {
  // Both lanes free and green: 20 s each. The ego is in the left lane.
  const auto in = ego_at(0, 10, 1, {lane(0, LightPhase::kGreen, 60, 200), lane(1, LightPhase::kGreen, 60, 200)});
  const auto d = select_lane(in, kKeepRight);
  EXPECT_EQ(d.rule, TargetRule::kAllPassLeastArrival);
  EXPECT_EQ(d.target_lane, 0);
  EXPECT_TRUE(d.lane_change);
  const auto paper = select_lane(in, kParams);
  EXPECT_EQ(paper.target_lane, 1) << "without the rule a tie keeps the current lane";
  EXPECT_FALSE(paper.lane_change);
}

TEST(TargetLane, KeepRightStillPassesASlowerVehicleAndCountsNearArrivalsAsEqual) {
  // The right lane 5/3 s later behind a slower car: the left lane wins, and the ego passes there.
  const auto overtake = ego_at(
      0, 10, 0, {lane(0, LightPhase::kGreen, 60, 200, FrontVehicle{5, 9}), lane(1, LightPhase::kGreen, 60, 200)});
  EXPECT_EQ(select_lane(overtake, kKeepRight).target_lane, 1);
  // Stop lines 1 m apart (0.1 s at 10 m/s) are within the tie: the right lane.
  const auto near = ego_at(0, 10, 1, {lane(0, LightPhase::kGreen, 60, 201), lane(1, LightPhase::kGreen, 60, 200)});
  EXPECT_EQ(select_lane(near, kKeepRight).target_lane, 0);
  // Beyond the tie (0.5 s later), the earlier lane.
  const auto later = ego_at(0, 10, 1, {lane(0, LightPhase::kGreen, 60, 205), lane(1, LightPhase::kGreen, 60, 200)});
  EXPECT_EQ(select_lane(later, kKeepRight).target_lane, 1);
}

TEST(TargetLane, KeepRightMovesBackRightWhenNoLanePasses) {
  // Red for 60 s, reached in 20 s: no lane passes. The paper keeps the lane;
  // keep right returns to the lane to the right, unless that one is blocked.
  const auto in = ego_at(0, 10, 1, {lane(0, LightPhase::kRed, 60, 200), lane(1, LightPhase::kRed, 60, 200)});
  const auto d = select_lane(in, kKeepRight);
  EXPECT_EQ(d.lanes[0].c_pass, CPass::kNonPass);
  EXPECT_EQ(d.rule, TargetRule::kNonePassKeepRight);
  EXPECT_EQ(d.target_lane, 0);
  EXPECT_TRUE(d.lane_change);
  const auto paper = select_lane(in, kParams);
  EXPECT_EQ(paper.rule, TargetRule::kNonePassKeep);
  EXPECT_EQ(paper.target_lane, 1);
  const auto from_right = select_lane(ego_at(0, 10, 0, in.lanes), kKeepRight);
  EXPECT_EQ(from_right.rule, TargetRule::kNonePassKeep);
  EXPECT_FALSE(from_right.lane_change);
  auto shared = kShared;
  shared.keep_right = true;
  auto behind_turner = in;
  behind_turner.lanes[0].left_turner = FrontVehicle{80, 0};
  const auto blocked_right = select_lane(behind_turner, shared);
  EXPECT_EQ(blocked_right.rule, TargetRule::kNonePassKeep);
  EXPECT_EQ(blocked_right.target_lane, 1);
}

TEST(TargetLane, UnderKeepRightTheChangeMarginGuardsOnlyAMoveToTheLeft) {
  auto params = kKeepRight;
  params.lane_change_margin_s = 2.0;
  // Both free and green, 20 s each: from the left lane, back right at once.
  const auto tie = ego_at(0, 10, 1, {lane(0, LightPhase::kGreen, 60, 200), lane(1, LightPhase::kGreen, 60, 200)});
  EXPECT_EQ(select_lane(tie, params).target_lane, 0);
  auto no_keep_right = params;
  no_keep_right.keep_right = false;
  EXPECT_EQ(select_lane(tie, no_keep_right).target_lane, 1);
  // From the right lane, the left must be more than 2 s earlier: 1 s is not enough, 3 s is.
  const auto one_s = ego_at(0, 10, 0, {lane(0, LightPhase::kGreen, 60, 210), lane(1, LightPhase::kGreen, 60, 200)});
  EXPECT_EQ(select_lane(one_s, params).target_lane, 0);
  const auto three_s = ego_at(0, 10, 0, {lane(0, LightPhase::kGreen, 60, 230), lane(1, LightPhase::kGreen, 60, 200)});
  EXPECT_EQ(select_lane(three_s, params).target_lane, 1);
}

namespace {

LaneSelectorParams next_green_window_rule() {
  LaneSelectorParams p;
  p.next_green_window = true;
  return p;
}
const LaneSelectorParams kNextGreenWindow = next_green_window_rule();

// Red for 20 s more, then a green that ends 27 s later, at 47 s.
LaneObservation red_then_27_s_of_green(double stop_line_s_m, std::optional<FrontVehicle> front = std::nullopt) {
  auto l = lane(0, LightPhase::kRed, 20, stop_line_s_m, front);
  l.next_green_ends_in_s = 47.0;
  return l;
}

}  // namespace

TEST(NextGreenWindowRule, AtRedAnArrivalAfterTheNextGreenHasEndedIsNonPass) {
  // The free road to a line 600 m ahead at 10 m/s: arrival at 60 s, after the red (PASS in the paper's
  // rule) but also after the green that follows it, in the next red.
  auto in = ego_at(0, 10, 0, {red_then_27_s_of_green(600)});
  EXPECT_EQ(assess_lane(in, in.lanes[0], kParams).c_pass, CPass::kPass);
  const auto a = assess_lane(in, in.lanes[0], kNextGreenWindow);
  EXPECT_EQ(a.c_pass, CPass::kNonPass);
  EXPECT_EQ(a.arrival_case, ArrivalCase::kAfterTheNextGreen);
  EXPECT_DOUBLE_EQ(a.arrival_time_s, 60.0);
}

TEST(NextGreenWindowRule, AnArrivalInsideTheNextGreenStillPasses) {
  auto in = ego_at(0, 10, 0, {red_then_27_s_of_green(300)});  // arrival at 30 s
  EXPECT_EQ(assess_lane(in, in.lanes[0], kNextGreenWindow).c_pass, CPass::kPass);
  in = ego_at(0, 10, 0, {red_then_27_s_of_green(150)});  // 15 s: still in the red
  EXPECT_EQ(assess_lane(in, in.lanes[0], kNextGreenWindow).c_pass, CPass::kNonPass);
}

TEST(NextGreenWindowRule, AQueueThatTheEgoReachesAfterTheNextGreenIsNonPass) {
  // One car standing 5 m before a line 700 m ahead: its tail moves at 20 + 2 + 2 = 24 s, the ego reaches
  // it at 69.5 s and the line at 70 s, after the green ends at 47 s.
  auto in = ego_at(0, 10, 0, {red_then_27_s_of_green(700, FrontVehicle{695, 0})});
  EXPECT_EQ(assess_lane(in, in.lanes[0], kParams).c_pass, CPass::kPass);
  const auto a = assess_lane(in, in.lanes[0], kNextGreenWindow);
  EXPECT_EQ(a.c_pass, CPass::kNonPass);
  EXPECT_EQ(a.arrival_case, ArrivalCase::kAfterTheNextGreen);
}

TEST(NextGreenWindowRule, WithoutTheNextGreensLengthTheRuleKeepsThePapers) {
  auto in = ego_at(0, 10, 0, {lane(0, LightPhase::kRed, 20, 600)});
  EXPECT_EQ(assess_lane(in, in.lanes[0], kNextGreenWindow).c_pass, CPass::kPass);
  EXPECT_FALSE(kParams.next_green_window) << "off by default: the paper's rule";
}
