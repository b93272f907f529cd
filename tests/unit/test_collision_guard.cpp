#include <gtest/gtest.h>

#include "vil/planner/collision_guard.hpp"

using namespace vil::planner;

namespace {

EgoObservation ego_at(double s, double v, int lane = 0, double e_y = 0.0) {
  EgoObservation e;
  e.s_m = s;
  e.speed_mps = v;
  e.lane_index = lane;
  e.e_y_m = e_y;
  return e;
}

}  // namespace

TEST(CollisionGuard, SilentWhenThereIsRoomToStopComfortably) {
  const CollisionGuardParams p;
  const auto d = guard_acceleration(p, ego_at(0, 10), {ObservedVehicle{0, 60.0, 0.0, 0.0, 4.6, 1.8}}, 0.5);
  EXPECT_FALSE(d.intervened);
  EXPECT_DOUBLE_EQ(d.accel_mps2, 0.5);
}

TEST(CollisionGuard, BrakesForACutInCloseAhead) {
  const CollisionGuardParams p;
  // 10 m/s toward a car standing 12 m ahead (bumper gap 7.4 m): 100 / (2 * 5.4) = 9.3 m/s2 needed, capped at 6.
  const auto d = guard_acceleration(p, ego_at(0, 10), {ObservedVehicle{0, 12.0, 0.0, 0.0, 4.6, 1.8}}, 1.0);
  EXPECT_TRUE(d.intervened);
  EXPECT_DOUBLE_EQ(d.accel_mps2, -6.0);
}

TEST(CollisionGuard, ANeighbourLaneCarOrOneBehindOrFasterIsIgnored) {
  const CollisionGuardParams p;
  const std::vector<ObservedVehicle> others = {ObservedVehicle{1, 8.0, 0.0, 0.0, 4.6, 1.8},    // next lane
                                               ObservedVehicle{0, -8.0, 0.0, 0.0, 4.6, 1.8},   // behind
                                               ObservedVehicle{0, 8.0, 0.0, 12.0, 4.6, 1.8}};  // ahead but pulling away
  EXPECT_FALSE(guard_acceleration(p, ego_at(0, 10), others, 0.0).intervened);
}

TEST(CollisionGuard, ACarInTheLaneTheEgoIsDriftingIntoCounts) {
  const CollisionGuardParams p;
  // Mid lane change: the ego's centre is 1.6 m left of lane 0's centre, the car in lane 1 is ahead.
  const auto d = guard_acceleration(p, ego_at(0, 4, 0, 1.6), {ObservedVehicle{1, 7.0, 0.0, 0.0, 4.6, 1.8}}, 0.0);
  EXPECT_TRUE(d.intervened);
  EXPECT_LT(d.accel_mps2, -3.0);
}

TEST(CollisionGuard, ABrakingLeaderIsPredictedToStop) {
  const CollisionGuardParams p;
  // Same speed, 19 m bumper gap: silent while the leader cruises...
  const ObservedVehicle cruising{0, 0.5 * (4.6 + p.ego_length_m) + 19.0, 0.0, 11.5, 4.6, 1.8, 0.0};
  EXPECT_FALSE(guard_acceleration(p, ego_at(0, 11.5), {cruising}, 0.0).intervened);
  // ... but at 4.5 m/s2 the leader stands 14.7 m on: 11.5^2 / (2 (19 + 14.69 - 3)) = 2.15 m/s2, still comfortable.
  ObservedVehicle braking = cruising;
  braking.accel_mps2 = -4.5;
  EXPECT_FALSE(guard_acceleration(p, ego_at(0, 11.5), {braking}, 0.0).intervened);
  // Later, 14 m behind it at 7 m/s: its stop 5.4 m on leaves 16.4 m, 4.0 m/s2 (matching its speed needs only 3.8).
  braking.s_m = 0.5 * (4.6 + p.ego_length_m) + 14.0;
  braking.speed_mps = 7.0;
  const auto d = guard_acceleration(p, ego_at(0, 11.5), {braking}, 0.0);
  EXPECT_TRUE(d.intervened);
  EXPECT_NEAR(d.accel_mps2, -11.5 * 11.5 / (2.0 * (14.0 + 49.0 / 9.0 - 3.0)), 1e-9);
}

namespace {

// The ego follows a stale plan (constant speed) behind a leader that brakes
// at 4.5 m/s2 to a stop, as in default-scenario seed 6 at t = 593 s; its
// acceleration follows the command through a first-order lag standing in
// for the powertrain. Returns the bumper gap at standstill.
double standstill_gap_behind_braking_leader(const CollisionGuardParams& p, double* peak_decel_mps2) {
  constexpr double kDt = 0.05, kLag = 0.3;
  double ego_s = 0.0, ego_v = 11.5, ego_a = 0.0;
  const double half_lengths_m = 0.5 * (4.6 + p.ego_length_m);
  double lead_s = 19.0 + half_lengths_m, lead_v = 11.5;
  *peak_decel_mps2 = 0.0;
  for (int k = 0; k < 400 && ego_v > 0.0; ++k) {
    const double lead_a = lead_v > 0.0 ? -4.5 : 0.0;
    const ObservedVehicle lead{0, lead_s, 0.0, lead_v, 4.6, 1.8, lead_a};
    const double cmd = guard_acceleration(p, ego_at(ego_s, ego_v), {lead}, 0.0).accel_mps2;
    ego_a += (cmd - ego_a) * kDt / kLag;
    *peak_decel_mps2 = std::max(*peak_decel_mps2, -ego_a);
    ego_v = std::max(0.0, ego_v + ego_a * kDt);
    ego_s += ego_v * kDt;
    lead_v = std::max(0.0, lead_v + lead_a * kDt);
    lead_s += lead_v * kDt;
  }
  return lead_s - ego_s - half_lengths_m;
}

}  // namespace

TEST(CollisionGuard, StopsOutsideTheTwinsCollisionThresholdBehindAHardBrakingLeader) {
  double peak = 0.0;
  const double gap = standstill_gap_behind_braking_leader(CollisionGuardParams{}, &peak);
  EXPECT_GE(gap, 2.5);
  EXPECT_LE(peak, 6.0);
  // The former guard (leader predicted at constant speed, 2 m margin) ends inside SUMO's minGap.
  CollisionGuardParams former;
  former.margin_m = 2.0;
  former.leader_braking_mps2 = 1e9;
  EXPECT_LT(standstill_gap_behind_braking_leader(former, &peak), 2.5);
}

namespace {

// A plan that moves the ego's centre from e_y_from to e_y_to (about
// lane_index's centre) in `change_s`, then keeps it there, over 5 s.
std::vector<PlanPoint2> lateral_plan(double e_y_from, double e_y_to, double change_s, double speed_mps) {
  std::vector<PlanPoint2> plan;
  for (int k = 0; k <= 50; ++k) {
    const double t = 0.1 * k;
    const double share = std::min(t / change_s, 1.0);
    plan.push_back(PlanPoint2{t, speed_mps * t, e_y_from + (e_y_to - e_y_from) * share, 0.0, 0.0, speed_mps, 0.0});
  }
  return plan;
}

}  // namespace

TEST(CollisionGuard, ACarStandingInTheLaneAChangeLeavesDoesNotBrakeTheEgo) {
  const CollisionGuardParams p;
  // Lane planner, demand 0.6, seed 3 at t = 590 s: 0.43 m right of lane 1's centre on the way to lane 0, 9.1 m/s,
  // a left-turner standing 19.6 m ahead in lane 1. Braking for it (3.4 m/s2) made the car behind in lane 0 hit
  // the ego; by the time the ego reaches it, its plan has it in lane 0.
  const auto ego = ego_at(0, 9.1, 1, -0.43);
  const std::vector<ObservedVehicle> turner = {ObservedVehicle{1, 19.6, 0.0, 0.0, 4.6, 1.8}};
  EXPECT_TRUE(guard_acceleration(p, ego, turner, 0.0).intervened);
  const auto plan = lateral_plan(-0.43, -p.lane_width_m, 1.5, 9.1);
  EXPECT_FALSE(guard_acceleration(p, ego, turner, 0.0, GuardLateralPlan{&plan, 1, 0.0}).intervened);
}

TEST(CollisionGuard, ACarStandingInTheLaneAChangeEntersBrakesTheEgo) {
  const CollisionGuardParams p;
  const auto ego = ego_at(0, 10, 0, 0.0);
  const std::vector<ObservedVehicle> ahead_in_target = {ObservedVehicle{1, 16.0, 0.0, 0.0, 4.6, 1.8}};
  EXPECT_FALSE(guard_acceleration(p, ego, ahead_in_target, 0.0).intervened);
  const auto plan = lateral_plan(0.0, p.lane_width_m, 1.0, 10.0);
  const auto d = guard_acceleration(p, ego, ahead_in_target, 0.0, GuardLateralPlan{&plan, 0, 0.0});
  EXPECT_TRUE(d.intervened);
  EXPECT_LT(d.accel_mps2, -3.0);
}

TEST(CollisionGuard, TheEgoIsPredictedToKeepItsOffsetFromThePlan) {
  const CollisionGuardParams p;
  // The plan keeps lane 0's centre, the ego has drifted 1.6 m left of it: the car ahead in lane 1 counts.
  const auto ego = ego_at(0, 4, 0, 1.6);
  const std::vector<ObservedVehicle> next_lane = {ObservedVehicle{1, 7.0, 0.0, 0.0, 4.6, 1.8}};
  const auto plan = lateral_plan(0.0, 0.0, 1.0, 4.0);
  EXPECT_TRUE(guard_acceleration(p, ego, next_lane, 0.0, GuardLateralPlan{&plan, 0, 2.0}).intervened);
}
