// The lane planner (issue 37): lane sequences and arrivals over the next
// lights, costed by predicted energy and travel time.
#include <gtest/gtest.h>

#include "planner_test_params.hpp"
#include "vil/planner/lane_planner.hpp"
#include "vil/planner/planner_core.hpp"

using namespace vil::planner;

namespace {

PlannedLight light(double stop_line_s_m, std::vector<GreenWindow> green, int lanes = 2) {
  PlannedLight l;
  l.stop_line_s_m = stop_line_s_m;
  l.green_by_lane.assign(static_cast<std::size_t>(lanes), green);
  l.known_until_s = green.empty() ? 0.0 : green.back().end_s + 40.0;
  l.queued_by_lane.assign(static_cast<std::size_t>(lanes), 0);
  l.blocked_by_lane.assign(static_cast<std::size_t>(lanes), false);
  return l;
}

LanePlanInput two_lanes(double ego_speed_mps) {
  LanePlanInput in;
  in.ego_speed_mps = ego_speed_mps;
  in.lane_speed_mps = {13.9, 13.9};
  return in;
}

LanePlan plan(const LanePlanInput& in, const LanePlannerParams& params = test::lane_planner()) {
  return plan_lanes(in, params, PointMassParams{}, test::paper_energy());
}

}  // namespace

TEST(LanePlanner, AGreenReachedAtTheLanesSpeedIsPassedInTheCurrentLane) {
  auto in = two_lanes(12.0);
  in.lights = {light(200.0, {{0.0, 30.0}})};
  const auto p = plan(in);
  ASSERT_TRUE(p.found);
  EXPECT_EQ(p.lanes, std::vector<int>{0});
  EXPECT_EQ(p.next_approach, LightApproach::kPass);
  EXPECT_EQ(p.lane_changes, 0);
  EXPECT_EQ(p.sequences, 2) << "each lane at the one light";
}

TEST(LanePlanner, EqualLanesKeepRightAndALaneChosenIsKeptUnlessTheOtherIsBetterByALaneChange) {
  LanePlannerParams params = test::lane_planner();
  params.lane_change_cost_j = 20000.0;  // less than keeping right saves over two lights
  auto in = two_lanes(12.0);
  in.current_lane = 1;
  in.lights = {light(200.0, {{0.0, 30.0}}), light(600.0, {{10.0, 60.0}})};
  EXPECT_EQ(plan(in, params).lanes, (std::vector<int>{0, 0}));
  auto no_keep_right = params;
  no_keep_right.keep_right_cost_j = 0.0;
  EXPECT_EQ(plan(in, no_keep_right).lanes, (std::vector<int>{1, 1}));
  // Red for 30 s more, two cars queued in the right lane: 4 s later there, which costs about what keeping right
  // saves. From the left lane, the last plan's lane holds.
  in.lights = {light(200.0, {{30.0, 60.0}})};
  in.lights[0].queued_by_lane = {2, 0};
  in.previous_target_lane = 1;
  const auto kept = plan(in, params);
  in.previous_target_lane = 0;
  const auto other = plan(in, params);
  EXPECT_EQ(kept.lanes.front(), 1);
  EXPECT_EQ(other.lanes.front(), 0);
}

TEST(LanePlanner, ALaneBlockedByAStandingBusAwayFromAQueueIsLeft) {
  auto in = two_lanes(10.0);
  in.lights = {light(300.0, {{0.0, 60.0}})};
  in.lights[0].blocked_by_lane[0] = true;
  const auto p = plan(in);
  EXPECT_EQ(p.lanes.front(), 1);
  EXPECT_EQ(p.lane_changes, 1);
  // Through the planner core: a bus standing 60 m ahead, 240 m before a green line, with nobody between.
  PlannerCoreParams params = test::planner_core(Strategy::kLanePlanner);
  PlannerCore core(params);
  PlannerInputs world;
  world.ego = EgoObservation{0.0, 10.0, 0.0, 0.0, 0, 0.0, 0.0};
  world.signals.push_back(ObservedSignal{300.0, {0, 1}, LightPhase::kGreen, 60.0, std::nullopt, {}});
  world.vehicles.push_back(ObservedVehicle{0, 60.0, 0.0, 0.0, 12.0, 2.5});
  auto crawling = world;
  crawling.ego.speed_mps = 3.0;
  PlannerCore slow(params);
  EXPECT_FALSE(slow.plan(crawling).decision.lane_change) << "below lane_change.min_speed_mps it plans no change now";
  const auto out = core.plan(world);
  EXPECT_EQ(out.decision.rule, TargetRule::kLanePlanner);
  EXPECT_EQ(out.decision.target_lane, 1);
  EXPECT_TRUE(out.decision.lane_change);
  // The same bus standing at the head of a queue at the line is part of the queue, not a blockage.
  world.vehicles = {ObservedVehicle{0, 292.0, 0.0, 0.0, 12.0, 2.5}};
  world.signals.front() = ObservedSignal{300.0, {0, 1},       LightPhase::kRed,
                                         5.0,   std::nullopt, {{LightPhase::kGreen, 40.0}, {LightPhase::kYellow, 3.0}}};
  PlannerCore fresh(params);
  EXPECT_EQ(fresh.plan(world).decision.target_lane, 0) << "a one-car queue that discharges long before the ego comes";
}

TEST(LanePlanner, ALaneWhoseQueueDischargesInTimeIsKept) {
  // Red for 10 s more, then 30 s of green; 150 m to go at 10 m/s: the ego arrives after 15 s.
  auto in = two_lanes(10.0);
  in.lights = {light(150.0, {{10.0, 40.0}})};
  in.lights[0].queued_by_lane = {3, 0};  // gone 2 s + 3 x 2 s after the green: at 18 s
  auto p = plan(in);
  EXPECT_EQ(p.lanes.front(), 0) << "a lane change would save 2 s behind the queue, which is not worth its cost";
  // A queue that holds the ego past the green's end is left.
  in.lights[0].queued_by_lane = {16, 0};
  p = plan(in);
  EXPECT_EQ(p.lanes.front(), 1);
}

TEST(LanePlanner, ATimedArrivalIsCheaperThanAStopAndAStopCostsItsRestart) {
  // Red for 20 s more, then green: 150 m away at 12 m/s the ego rolls up as it opens instead of waiting.
  auto in = two_lanes(12.0);
  in.lights = {light(150.0, {{20.0, 50.0}})};
  const auto p = plan(in);
  EXPECT_EQ(p.next_approach, LightApproach::kTimed);
  EXPECT_NEAR(p.next_arrival_s, 20.0 + LanePlannerParams{}.start_up_lost_time_s, 1e-9);
  // 40 m away, the crawl that arrives as it opens is below the rolling speed: a stop.
  in.lights = {light(40.0, {{20.0, 50.0}})};
  EXPECT_EQ(plan(in).next_approach, LightApproach::kStop);
}

TEST(LanePlanner, TiesAreBrokenTowardTheCurrentLaneAndTheSameInputGivesTheSamePlan) {
  for (int current = 0; current < 2; ++current) {
    auto in = two_lanes(10.0);
    in.current_lane = current;
    in.lights = {light(200.0, {{5.0, 35.0}}), light(500.0, {{30.0, 60.0}}), light(800.0, {{50.0, 90.0}})};
    LanePlannerParams no_keep_right = test::lane_planner();
    no_keep_right.keep_right_cost_j = 0.0;
    const auto a = plan(in, no_keep_right), b = plan(in, no_keep_right);
    EXPECT_EQ(a.lanes, (std::vector<int>{current, current, current}));
    EXPECT_EQ(a.lanes, b.lanes);
    EXPECT_EQ(a.cost, b.cost);
    EXPECT_GE(a.sequences, 8) << "every sequence of two lanes over three lights";
  }
}

TEST(LanePlanner, KeepLaneSearchesTheCurrentLaneOnly) {
  auto in = two_lanes(10.0);
  in.lights = {light(300.0, {{0.0, 60.0}})};
  in.lights[0].blocked_by_lane[0] = true;
  in.keep_lane = true;
  const auto p = plan(in);
  EXPECT_EQ(p.lanes.front(), 0);
  EXPECT_EQ(p.next_approach, LightApproach::kUnknown) << "no green it can use in a blocked lane";
}
