#include <gtest/gtest.h>

#include <cmath>

#include "planner_test_params.hpp"
#include "vil/planner/lane_change.hpp"

using namespace vil::planner;

namespace {

constexpr double kLaneWidth = 3.5;

LaneChangeProblem base_problem(double v0) {
  LaneChangeProblem p;
  p.s0_m = 0.0;
  p.v0_mps = v0;
  p.y_target_m = kLaneWidth;  // one lane to the left
  p.e_y_min_m = -0.5 * kLaneWidth;
  p.e_y_max_m = 1.5 * kLaneWidth;
  p.torque0_nm = 0.0;
  return p;
}

SurroundingVehicleState car(double s, double lane, double v) {
  SurroundingVehicleState c;
  c.s_m = s;
  c.e_y_m = lane * kLaneWidth;
  c.speed_mps = v;
  return c;
}

// These tests judge the plan, not its solve time (bench_planner measures
// that): the CPU limit is lifted so that a slow build (the sanitizer tier)
// still reaches the solution the limit would cut off.
NlpSettings settings_without_time_limit() {
  NlpSettings s;
  s.max_cpu_time_s = 1e6;
  return s;
}

LaneChangeSolution plan(LaneChangeProblem& p) {
  const auto fs = select_free_space(p, 0.5 * kLaneWidth, 4.6);
  EXPECT_TRUE(fs.has_value());
  if (fs) {
    p.free_space = *fs;
  }
  return solve_lane_change(p, settings_without_time_limit());
}

void expect_valid(const LaneChangeProblem& p, const LaneChangeSolution& sol) {
  ASSERT_TRUE(sol.ok()) << sol.nlp.solver_status;
  for (const auto& v : check_lane_change_plan(p, sol, 1e-4)) {
    ADD_FAILURE() << v;
  }
  EXPECT_NEAR(sol.e_y_m.back(), p.y_target_m, p.terminal_y_tol_m + 1e-6);
  EXPECT_LE(std::fabs(sol.e_psi_rad.back()), p.terminal_psi_tol_rad + 1e-6);
}

}  // namespace

TEST(LaneChange, EmptyRoadReachesTheTargetLaneWithinTheTerminalTolerances) {
  auto p = base_problem(10.0);
  const auto sol = plan(p);
  expect_valid(p, sol);
}

TEST(LaneChange, TwoVehiclesKeepAtLeastDminFromEveryPolytope) {
  auto p = base_problem(10.0);
  p.vehicles = {car(15.0, 0, 8.0), car(-25.0, 1, 10.0)};  // slow car ahead in our lane, car behind in the target lane
  const auto sol = plan(p);
  expect_valid(p, sol);
}

TEST(LaneChange, SixVehiclesInBothLanes) {
  auto p = base_problem(11.0);
  p.vehicles = {car(20.0, 0, 8.0),   car(60.0, 0, 9.0),  car(-30.0, 0, 10.0),
                car(-40.0, 1, 11.0), car(70.0, 1, 12.0), car(130.0, 1, 12.0)};
  const auto sol = plan(p);
  expect_valid(p, sol);
  // Every planned point keeps d_min from every vehicle (checked point by point, independently).
  for (std::size_t i = 1; i < sol.s_m.size(); ++i) {
    for (int m = 0; m < 6; ++m) {
      EXPECT_GE(distance_to_vehicle_m(p, m, static_cast<int>(i), sol.s_m[i], sol.e_y_m[i]), p.d_min_m - 1e-4);
    }
  }
}

TEST(LaneChange, VehiclesOutOfTheEgosReachAddNoConstraintsAndLeaveThePlanAsItWas) {
  auto near = base_problem(10.0);
  near.vehicles = {car(15.0, 0, 8.0), car(-25.0, 1, 10.0)};
  const auto sol_near = plan(near);
  expect_valid(near, sol_near);
  // The car ahead is reachable from about 2 s on, the one behind the ego
  // from about 3 s on: some of their steps are out of reach as well.
  EXPECT_GT(sol_near.obca_pairs, 0);
  EXPECT_LT(sol_near.obca_pairs, 2 * kHorizonSteps);

  auto far = near;
  // 300 m ahead and faster than the ego can go; 300 m behind and slower.
  far.vehicles.push_back(car(300.0, 1, 14.0));
  far.vehicles.push_back(car(-300.0, 0, 5.0));
  const auto sol_far = plan(far);
  expect_valid(far, sol_far);
  EXPECT_EQ(sol_far.obca_pairs, sol_near.obca_pairs);
  ASSERT_EQ(sol_far.s_m.size(), sol_near.s_m.size());
  for (std::size_t i = 0; i < sol_near.s_m.size(); ++i) {
    EXPECT_NEAR(sol_far.s_m[i], sol_near.s_m[i], 1e-9);
    EXPECT_NEAR(sol_far.e_y_m[i], sol_near.e_y_m[i], 1e-9);
  }
}

TEST(LaneChange, FreeSpaceSelectionPicksTheGapNearTheConstantSpeedEndPoint) {
  auto p = base_problem(10.0);  // ends near s = 50 m at constant speed
  // At the end of the horizon these are at 30, 70 and 140 m: the gap 30..70 holds 50 m.
  p.vehicles = {car(-20.0, 1, 10.0), car(20.0, 1, 10.0), car(90.0, 1, 10.0)};
  const auto fs = select_free_space(p, 0.5 * kLaneWidth, 4.6);
  ASSERT_TRUE(fs);
  EXPECT_EQ(fs->rear_vehicle, 0);
  EXPECT_EQ(fs->front_vehicle, 1);
  EXPECT_LT(fs->s_min_m, 50.0);
  EXPECT_GT(fs->s_max_m, 50.0);
}

TEST(LaneChange, BlockedTargetLaneHasNoFreeSpaceOrFailsToSolve) {
  auto p = base_problem(10.0);
  // A platoon filling the target lane bumper to bumper beside and around the ego.
  for (int k = -8; k <= 12; ++k) {
    p.vehicles.push_back(car(5.5 * k, 1, 10.0));
  }
  EXPECT_FALSE(select_free_space(p, 0.5 * kLaneWidth, 4.6).has_value());
  // Forcing a free space inside the platoon: the solver must report failure.
  p.free_space = FreeSpace{40.0, 45.0, -1, -1};
  const auto sol = solve_lane_change(p, NlpSettings{});
  EXPECT_FALSE(sol.ok());
  EXPECT_FALSE(sol.nlp.solver_status.empty());
}

TEST(LaneChangePrediction, ABrakingVehicleIsPredictedToStopAndACruisingOneKeepsItsSpeed) {
  vil::planner::SurroundingVehicleState braking;
  braking.s_m = 100.0;
  braking.speed_mps = 10.0;
  braking.accel_mps2 = -2.0;
  EXPECT_DOUBLE_EQ(vil::planner::predicted_s_m(braking, 2.0), 100.0 + 20.0 - 4.0);
  EXPECT_DOUBLE_EQ(vil::planner::predicted_s_m(braking, 10.0), 125.0);  // stands after 5 s, 25 m on
  vil::planner::SurroundingVehicleState cruising = braking;
  cruising.accel_mps2 = 1.0;  // accelerating: constant speed, as the paper predicts
  EXPECT_DOUBLE_EQ(vil::planner::predicted_s_m(cruising, 5.0), 150.0);
  // With a speed cap it accelerates to the cap, then holds it: 2 s to 12 m/s (22 m), then 3 s at 12.
  cruising.speed_cap_mps = 12.0;
  EXPECT_DOUBLE_EQ(vil::planner::predicted_s_m(cruising, 5.0), 100.0 + 22.0 + 36.0);
  cruising.speed_cap_mps = 8.0;  // already above it: constant speed
  EXPECT_DOUBLE_EQ(vil::planner::predicted_s_m(cruising, 5.0), 150.0);
}

// Default-scenario seeds 7 and 8 (proposed): the ego, a point in OBCA, came
// out of a lane change less than SUMO's 2.5 m minGap behind a car in the
// target lane, since the car's rectangle was not grown by the ego's own
// half-length. Checked here on the bodies, independently of the polytopes.
TEST(LaneChange, TheEgosBodyKeepsThreeMetresBumperToBumperFromEveryVehicle) {
  auto p = base_problem(10.0);
  p.vehicles = {car(16.0, 0, 7.0), car(25.0, 1, 11.0), car(-20.0, 1, 10.0)};
  const auto sol = plan(p);
  expect_valid(p, sol);
  for (std::size_t i = 1; i < sol.s_m.size(); ++i) {
    for (const auto& v : p.vehicles) {
      const double s_v = predicted_s_m(v, kHorizonDt_s * static_cast<double>(i));
      const bool side_by_side = std::fabs(sol.e_y_m[i] - v.e_y_m) < 0.5 * (v.width_m + p.ego_width_m);
      const double bumper_gap = std::fabs(s_v - sol.s_m[i]) - 0.5 * (v.length_m + p.ego_length_m);
      if (side_by_side) {
        EXPECT_GE(bumper_gap, 3.0 - 1e-3) << "step " << i << " vehicle at " << v.s_m;
      }
    }
  }
}

TEST(LaneChangeObstacles, KeepsTheNearestPerLaneAndSideAndTheFreeSpaceBounds) {
  auto p = base_problem(10.0);
  // A queue of six in the current lane ahead, three behind in each lane, and
  // a gap far behind in the target lane that the free space is taken to use.
  for (double s : {15.0, 25.0, 35.0, 45.0, 55.0, 65.0}) p.vehicles.push_back(car(s, 0, 5.0));
  for (double s : {-10.0, -20.0, -30.0}) p.vehicles.push_back(car(s, 0, 5.0));
  for (double s : {-12.0, -24.0, -36.0}) p.vehicles.push_back(car(s, 1, 5.0));
  p.free_space.rear_vehicle = 11;   // target lane at -36 m
  p.free_space.front_vehicle = 10;  // target lane at -24 m
  keep_nearest_obstacles(p, kLaneWidth, 2);
  std::vector<double> kept;
  for (const auto& v : p.vehicles) kept.push_back(v.s_m + 1000.0 * std::round(v.e_y_m / kLaneWidth));
  EXPECT_EQ(kept, (std::vector<double>{15.0, 25.0, -10.0, -20.0, 988.0, 976.0, 964.0}));
  ASSERT_EQ(p.free_space.rear_vehicle, 6);
  ASSERT_EQ(p.free_space.front_vehicle, 5);
  EXPECT_DOUBLE_EQ(p.vehicles[6].s_m, -36.0);
  EXPECT_DOUBLE_EQ(p.vehicles[5].s_m, -24.0);
}

TEST(LaneChangeObstacles, APlanAgainstTheNearestKeepsDminFromEveryVehicleOfADenseRoad) {
  auto full = base_problem(10.0);
  for (int k = -3; k <= 3; ++k) {
    full.vehicles.push_back(car(25.0 * k + 12.5, 0, 10.0));
  }
  for (int k = -4; k <= 6; ++k) {
    if (k < 0 || k > 2) full.vehicles.push_back(car(18.0 * k, 1, 10.0));  // a gap from -18 to 54 m
  }
  const auto fs = select_free_space(full, 0.5 * kLaneWidth, 4.6);
  ASSERT_TRUE(fs);
  full.free_space = *fs;
  auto pruned = full;
  keep_nearest_obstacles(pruned, kLaneWidth, 2);
  EXPECT_LE(pruned.vehicles.size(), 8U);
  const auto sol = solve_lane_change(pruned, settings_without_time_limit());
  ASSERT_TRUE(sol.ok()) << sol.nlp.solver_status;
  for (const auto& v : check_lane_change_plan(full, sol, 1e-4)) {
    ADD_FAILURE() << v;
  }
}

TEST(LaneChange, AGapAheadOfATargetLaneVehicleIsNotChosenWhenTheOwnLaneBlocksThePassing) {
  // Both lanes brake for a queue (seed 1, t = 270 s): the gap between the
  // second and third target-lane cars lies nearest the constant-speed end
  // point, but reaching it means passing the first two in the ego's own lane,
  // where a car brakes to a stop only metres beyond them.
  auto p = base_problem(9.4);
  p.e_psi_bound_rad = 0.25;  // planner.yaml's
  const auto braking = [](double s, double lane, double v, double a) {
    auto c = car(s, lane, v);
    c.accel_mps2 = a;
    return c;
  };
  p.vehicles = {braking(21.6, 1, 7.54, -1.42), braking(38.3, 1, 6.0, -2.18), braking(52.4, 1, 5.17, -1.27),
                braking(36.9, 0, 6.66, -0.84)};
  const auto fs = select_free_space(p, 0.5 * kLaneWidth, 4.6);
  ASSERT_TRUE(fs);
  EXPECT_EQ(fs->rear_vehicle, -1);
  EXPECT_EQ(fs->front_vehicle, 0);
  // With the own lane clear and the ego at the speed limit, it passes them,
  // and the gap nearer its constant-speed end point is taken.
  p.vehicles.pop_back();
  p.v0_mps = 13.9;
  const auto open = select_free_space(p, 0.5 * kLaneWidth, 4.6);
  ASSERT_TRUE(open);
  EXPECT_EQ(open->rear_vehicle, 1);
}

TEST(LaneChange, AGapBehindAFasterTargetLaneCarAlongsideIsOutOfReachWithACarCloseBehind) {
  // A queue moving off after the green (seed 1, t = 669 s): to get behind the
  // faster car alongside, the ego would brake in front of the car behind it.
  auto p = base_problem(5.76);
  p.e_psi_bound_rad = 0.25;  // planner.yaml's
  const auto moving_off = [](double s, double lane, double v, double a, double cap) {
    auto c = car(s, lane, v);
    c.accel_mps2 = a;
    c.speed_cap_mps = cap;
    return c;
  };
  p.vehicles = {moving_off(-15.19, 1, 4.18, 2.38, 5.55), moving_off(-4.86, 1, 5.55, 2.53, 7.07),
                moving_off(6.57, 1, 7.07, 0.0, 0.0),     moving_off(19.37, 1, 8.47, 0.0, 0.0),
                moving_off(-10.39, 0, 4.21, 2.50, 5.76), moving_off(20.25, 0, 8.86, 0.0, 0.0)};
  // Every other gap is too short or out of reach: the target lane is blocked.
  EXPECT_FALSE(select_free_space(p, 0.5 * kLaneWidth, 4.6).has_value());
  // Without the car behind the ego can drop back, and that gap is taken.
  p.vehicles.erase(p.vehicles.begin() + 4);
  const auto open = select_free_space(p, 0.5 * kLaneWidth, 4.6);
  ASSERT_TRUE(open);
  EXPECT_EQ(open->rear_vehicle, 0);
  EXPECT_EQ(open->front_vehicle, 1);
}

namespace {

// A platoon in the target lane, 10 m apart (too close for the ego) from s = -30 to +30 m, at the ego's 10 m/s.
LaneChangeProblem beside_a_platoon() {
  auto p = base_problem(10.0);
  for (int k = -3; k <= 3; ++k) p.vehicles.push_back(car(10.0 * k, 1, 10.0));
  return p;
}

}  // namespace

TEST(GapApproach, APlatoonAlongsideLeavesNoGapWithinTheHorizonButOneBehindItWithinReach) {
  const auto p = beside_a_platoon();
  ASSERT_FALSE(select_free_space(p, 0.5 * kLaneWidth, p.ego_length_m));
  GapApproachLimits limits;
  const auto gap = reach_gap(p, 0.5 * kLaneWidth, limits);
  ASSERT_TRUE(gap);
  EXPECT_EQ(gap->rear_vehicle, -1) << "the only gap long enough is behind the platoon";
  EXPECT_EQ(gap->front_vehicle, 0) << "behind its last car";
  EXPECT_GT(gap->beside_in_s, kHorizonSteps * kHorizonDt_s);
  // Beside the gap then: behind the last car's enlarged rectangle, at an average speed of at least min_speed.
  const double last_car_s = -30.0 + 10.0 * gap->beside_in_s;
  EXPECT_LE(gap->beside_s_m, last_car_s - (p.ego_length_m + p.enlarge_long_m + p.d_min_m));
  EXPECT_GE(gap->beside_s_m, limits.min_speed_mps * gap->beside_in_s);
}

TEST(GapApproach, TheReferenceSlowsToArriveBesideTheGapInTime) {
  const auto p = beside_a_platoon();
  const auto gap = reach_gap(p, 0.5 * kLaneWidth, GapApproachLimits{});
  ASSERT_TRUE(gap);
  const auto ref = gap_approach_reference(p, *gap);
  ASSERT_EQ(ref.size(), static_cast<std::size_t>(kHorizonSteps));
  EXPECT_DOUBLE_EQ(ref.front(), p.v0_mps);
  EXPECT_LT(ref.back(), p.v0_mps - 1.0);
  for (std::size_t i = 1; i < ref.size(); ++i) {
    EXPECT_LE(ref[i - 1] - ref[i], p.gap_decel_max_mps2 * kHorizonDt_s + 1e-9) << "within the comfort deceleration";
  }
  // Held after the horizon, the reference's speed covers the way to the gap in the time the approach says.
  const double held_s = gap->beside_in_s - kHorizonSteps * kHorizonDt_s;
  double covered = 0.0;
  for (const double v : ref) covered += v * kHorizonDt_s;
  covered += ref.back() * held_s;
  EXPECT_NEAR(covered, gap->beside_s_m - p.s0_m, 1.0);
}

TEST(GapApproach, TheDecisionPointTheLookaheadAndTheMinimumSpeedBoundTheGapsReached) {
  const auto p = beside_a_platoon();
  GapApproachLimits before_the_light;
  before_the_light.last_s_m = 30.0;  // a stop line close ahead
  EXPECT_FALSE(reach_gap(p, 0.5 * kLaneWidth, before_the_light));
  GapApproachLimits brisk;
  brisk.min_speed_mps = 9.0;  // dropping behind the platoon takes slowing well below that
  const auto ahead = reach_gap(p, 0.5 * kLaneWidth, brisk);
  ASSERT_TRUE(ahead);
  EXPECT_EQ(ahead->rear_vehicle, 6) << "it speeds up past the platoon instead";
  GapApproachLimits short_sight;
  short_sight.lookahead_s = 6.0;
  EXPECT_FALSE(reach_gap(p, 0.5 * kLaneWidth, short_sight));
}

TEST(GapApproach, WithACarCloseBehindInItsOwnLaneTheEgoSpeedsUpPastThePlatoonInstead) {
  auto p = beside_a_platoon();
  p.vehicles.push_back(car(-8.0, 0, 10.0));
  const auto gap = reach_gap(p, 0.5 * kLaneWidth, GapApproachLimits{});
  ASSERT_TRUE(gap);
  EXPECT_EQ(gap->rear_vehicle, 6) << "ahead of the platoon's first car";
  EXPECT_EQ(gap->front_vehicle, -1);
  EXPECT_GT(gap->beside_s_m, 30.0 + 10.0 * gap->beside_in_s);
}

TEST(LaneChange, TheRearGapRuleIsUnRegulation157s) {
  const RearGapRule rule = test::un_r157_rear_gap();
  EXPECT_NEAR(rear_gap_needed_m(7.8, 10.5, rule), 2.7 * 0.4 + 2.7 * 2.7 / 6.0 + 7.8, 1e-9);
  EXPECT_NEAR(rear_gap_needed_m(12.0, 9.0, rule), 12.0, 1e-9) << "a slower car behind: the time gap alone";
  LaneChangeProblem p;
  p.s0_m = 100.0;
  p.v0_mps = 7.8;
  p.vehicles.push_back({100.0 - 4.6 - 6.3, 3.5, 10.5});  // 6.3 m bumper to bumper behind
  p.vehicles.push_back({120.0, 3.5, 10.5});
  FreeSpace fs;
  fs.rear_vehicle = 0;
  ASSERT_TRUE(rear_gap_short_m(p, fs, rule).has_value());
  EXPECT_NEAR(*rear_gap_short_m(p, fs, rule), 6.3, 1e-9);
  p.vehicles[0].s_m -= 4.0;
  EXPECT_FALSE(rear_gap_short_m(p, fs, rule).has_value()) << "10.3 m: enough";
  fs.rear_vehicle = 1;
  EXPECT_FALSE(rear_gap_short_m(p, fs, rule).has_value()) << "a rear vehicle ahead of the ego is passed by slowing";
  fs.rear_vehicle = -1;
  EXPECT_FALSE(rear_gap_short_m(p, fs, rule).has_value());
}
