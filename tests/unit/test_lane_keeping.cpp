#include <gtest/gtest.h>

#include <cmath>

#include "planner_test_params.hpp"
#include "vil/planner/lane_keeping.hpp"

using namespace vil::planner;

namespace {

struct Scenario {
  const char* name;
  double v0_mps;
  double torque0_nm;
  std::optional<FrontVehiclePrediction> front;  // relative to s0 = 0
  double v_legal_mps;
};

std::vector<Scenario> scenarios() {
  std::vector<Scenario> out;
  // Free road from several speeds.
  for (double v0 : {0.0, 4.0, 8.0, 12.0, 13.9}) {
    out.push_back({"free road", v0, 0.0, std::nullopt, 13.9});
  }
  // Slower front vehicle at several gaps and speeds.
  for (double gap : {40.0, 70.0}) {
    for (double vf : {5.0, 9.0}) {
      out.push_back({"slow front car", 12.0, 0.0, FrontVehiclePrediction{gap, vf}, 13.9});
    }
  }
  // Stopped car ahead.
  for (double gap : {60.0, 90.0, 120.0}) {
    out.push_back({"stopped car", 10.0, 0.0, FrontVehiclePrediction{gap, 0.0}, 13.9});
  }
  // Red light, NONPASS: a standing virtual vehicle at the stop line.
  for (double stop_line : {50.0, 80.0, 110.0}) {
    for (double v0 : {8.0, 12.0}) {
      out.push_back({"red light NONPASS", v0, 0.0, stop_line_as_front_vehicle(stop_line, 10.0), 13.9});
    }
  }
  // Green light, PASS: drive on at the legal speed, with and without a current input.
  for (double v0 : {6.0, 11.0}) {
    out.push_back({"green PASS", v0, 300.0, std::nullopt, 13.9});
  }
  out.push_back({"green PASS, lower legal speed", 13.0, 0.0, std::nullopt, 11.1});
  return out;
}

LaneKeepingProblem make_problem(const Scenario& sc, bool energy) {
  LaneKeepingProblem p = test::lane_keeping_problem();
  p.s0_m = 0.0;
  p.v0_mps = sc.v0_mps;
  p.torque0_nm = sc.torque0_nm;
  p.v_max_mps = sc.v_legal_mps;
  p.front = sc.front;
  p.v_ref_mps = flow_speed_reference(sc.v_legal_mps, sc.front, 0.0, sc.v0_mps, FlowSpeedParams{});
  p.energy_term = energy;
  return p;
}

}  // namespace

TEST(LaneKeeping, TableOfScenariosSatisfiesEveryConstraintAndEnergyNeverExceedsBaseline) {
  const auto table = scenarios();
  ASSERT_GE(table.size(), 20u);
  LaneKeepingPlanner planner;
  for (const auto& sc : table) {
    SCOPED_TRACE(std::string(sc.name) + " v0=" + std::to_string(sc.v0_mps));
    const auto energy_problem = make_problem(sc, true);
    const auto baseline_problem = make_problem(sc, false);
    const auto with_energy = planner.solve_cold(energy_problem);
    const auto baseline = planner.solve_cold(baseline_problem);
    ASSERT_TRUE(with_energy.ok()) << with_energy.nlp.solver_status;
    ASSERT_TRUE(baseline.ok()) << baseline.nlp.solver_status;
    for (const auto& v : check_lane_keeping_plan(energy_problem, with_energy, 1e-5)) {
      ADD_FAILURE() << "energy plan: " << v;
    }
    for (const auto& v : check_lane_keeping_plan(baseline_problem, baseline, 1e-5)) {
      ADD_FAILURE() << "baseline plan: " << v;
    }
    const double e_energy = plan_energy_j(energy_problem.energy, with_energy.v_mps, with_energy.torque_nm);
    const double e_base = plan_energy_j(baseline_problem.energy, baseline.v_mps, baseline.torque_nm);
    EXPECT_LE(e_energy, e_base + 1.0 + 1e-4 * e_base) << "energy-aware " << e_energy << " J, baseline " << e_base;
  }
}

TEST(LaneKeeping, RedLightNonPassStopsBeforeTheStopLine) {
  Scenario sc{"red", 12.0, 0.0, stop_line_as_front_vehicle(60.0, 10.0), 13.9};
  LaneKeepingPlanner planner;
  const auto sol = planner.solve_cold(make_problem(sc, true));
  ASSERT_TRUE(sol.ok()) << sol.nlp.solver_status;
  for (const double s : sol.s_m) {
    EXPECT_LE(s, 60.0 + 1e-5);
  }
  // It slows along the comfortable approach: from the horizon's end it can
  // still stop at the line braking at the approach deceleration (+10 %).
  const double v_end = sol.v_mps.back();
  EXPECT_LT(v_end, sc.v0_mps - 4.0);
  EXPECT_LE(v_end * v_end / (2.0 * 1.1 * FlowSpeedParams{}.approach_decel_mps2), 60.0 - sol.s_m.back());
}

TEST(LaneKeeping, FreeRoadAcceleratesTowardTheLegalSpeedAndFixesTheFirstInput) {
  Scenario sc{"free", 5.0, 123.0, std::nullopt, 13.9};
  LaneKeepingPlanner planner;
  const auto sol = planner.solve_cold(make_problem(sc, true));
  ASSERT_TRUE(sol.ok());
  EXPECT_NEAR(sol.torque_nm[0], 123.0, 1e-6);
  EXPECT_GT(sol.v_mps.back(), 9.0);
}

TEST(LaneKeeping, EnergyTermIsTheClippedCostExactly) {
  // With the energy term the epigraph slack equals max(l_e, 0) at the optimum.
  Scenario sc{"free", 8.0, 0.0, std::nullopt, 13.9};
  const auto p = make_problem(sc, true);
  LaneKeepingPlanner planner;
  const auto sol = planner.solve_cold(p);
  ASSERT_TRUE(sol.ok());
  const std::size_t first_slack = 2 * 51 + 50;
  for (std::size_t i = 0; i < 50; ++i) {
    const double clipped = p.energy.clipped_power_w(sol.torque_nm[i], sol.v_mps[i]);
    // Stage powers are kW; the interior point leaves the slack within 0.01 W of the clipped cost.
    EXPECT_NEAR(sol.nlp.x[first_slack + i], clipped, 1e-2 + 1e-6 * clipped) << i;
  }
}

TEST(LaneKeeping, WarmStartFromTheShiftedPreviousPlanGivesTheSameAnswer) {
  Scenario sc{"slow front", 12.0, 0.0, FrontVehiclePrediction{50.0, 8.0}, 13.9};
  LaneKeepingPlanner planner;
  const auto first = planner.solve_cold(make_problem(sc, true));
  ASSERT_TRUE(first.ok());
  auto next = make_problem(sc, true);
  next.s0_m = first.s_m[10];
  next.v0_mps = first.v_mps[10];
  next.torque0_nm = first.torque_nm[10];
  next.front = FrontVehiclePrediction{50.0 + 8.0, 8.0};
  next.v_ref_mps = flow_speed_reference(13.9, next.front, next.s0_m, next.v0_mps, FlowSpeedParams{});
  const auto warm = planner.solve(next, 10);
  LaneKeepingPlanner fresh;
  const auto cold = fresh.solve_cold(next);
  ASSERT_TRUE(warm.ok() && cold.ok());
  for (std::size_t i = 0; i < warm.v_mps.size(); ++i) {
    EXPECT_NEAR(warm.v_mps[i], cold.v_mps[i], 1e-3) << i;
  }
}

TEST(LaneKeeping, CheckerCatchesAViolatedPlan) {
  Scenario sc{"stopped", 10.0, 0.0, FrontVehiclePrediction{60.0, 0.0}, 13.9};
  const auto p = make_problem(sc, true);
  LaneKeepingPlanner planner;
  auto sol = planner.solve_cold(p);
  ASSERT_TRUE(sol.ok());
  sol.s_m[30] += 20.0;
  EXPECT_FALSE(check_lane_keeping_plan(p, sol, 1e-5).empty());
}

TEST(LaneKeeping, BrakeTorqueHeldAtStandstillStaysFeasible) {
  LaneKeepingProblem p = test::lane_keeping_problem();
  p.v0_mps = 0.0;
  p.torque0_nm = -3000.0;  // the actuator unit still holds the brake
  p.v_ref_mps = flow_speed_reference(13.9, std::nullopt, 0.0, 0.0, FlowSpeedParams{});
  LaneKeepingPlanner planner;
  const auto sol = planner.solve_cold(p);
  ASSERT_TRUE(sol.ok()) << sol.nlp.solver_status;
  EXPECT_TRUE(check_lane_keeping_plan(p, sol, 1e-5).empty());
  EXPECT_GT(sol.v_mps.back(), 2.0);
}

// Default-scenario seed 6 at t = 4 s: at the legal speed, with the torque
// that holds it against drag as the fixed first input, the point-mass model
// (no resistance) steps just above v_max; v_1 <= v_max made it infeasible.
TEST(LaneKeeping, CruisingAtTheLegalSpeedWithAPositiveFirstInputStaysFeasible) {
  Scenario sc{"at the limit", 13.89, 70.0, std::nullopt, 13.9};
  const auto p = make_problem(sc, false);
  ASSERT_GT(p.v0_mps + kHorizonDt_s / (p.vehicle.mass_kg * p.vehicle.wheel_radius_m) * 70.0, p.v_max_mps);
  LaneKeepingPlanner planner;
  const auto sol = planner.solve_cold(p);
  ASSERT_TRUE(sol.ok()) << sol.nlp.solver_status;
  EXPECT_TRUE(check_lane_keeping_plan(p, sol, 1e-5).empty());
  EXPECT_LE(sol.v_mps.back(), p.v_max_mps + 1e-6);
}

// Standing in a queue closer behind the car ahead than d_safe (the collision
// guard stops 3 m behind; d_safe is 10 m): the paper's gap constraint cannot
// hold at step 1, and the plan is to stay put rather than an emergency stop.
TEST(LaneKeeping, StandingCloserThanDSafeBehindAStandingCarStaysFeasibleAndStill) {
  Scenario sc{"queue", 0.0, -500.0, FrontVehiclePrediction{7.6, 0.0}, 13.9};
  const auto p = make_problem(sc, true);
  LaneKeepingPlanner planner;
  const auto sol = planner.solve_cold(p);
  ASSERT_TRUE(sol.ok()) << sol.nlp.solver_status;
  EXPECT_TRUE(check_lane_keeping_plan(p, sol, 1e-5).empty());
  for (double s : sol.s_m) EXPECT_LT(s, 1e-3);
}

// A cut-in 9 m ahead, 4 m/s slower: the plan brakes as hard as the model allows until the gap can be kept.
TEST(LaneKeeping, ACutInCloserThanTheGapConstraintAllowsGivesAFullBrakingPlan) {
  Scenario sc{"cut-in", 12.0, 0.0, FrontVehiclePrediction{9.0, 8.0}, 13.9};
  const auto p = make_problem(sc, true);
  LaneKeepingPlanner planner;
  const auto sol = planner.solve_cold(p);
  ASSERT_TRUE(sol.ok()) << sol.nlp.solver_status;
  EXPECT_TRUE(check_lane_keeping_plan(p, sol, 1e-5).empty());
  EXPECT_NEAR(sol.torque_nm[1], p.vehicle.torque_brake_min_nm, 1.0);
  EXPECT_LT(sol.v_mps[10], 8.0 + 1e-3);
}

TEST(FlowSpeedReference, FreeRoadAndAFasterFrontVehicleGiveTheLegalSpeed) {
  const FlowSpeedParams flow;
  for (const auto& front : {std::optional<FrontVehiclePrediction>{}, std::optional(FrontVehiclePrediction{20.0, 14.0}),
                            std::optional(FrontVehiclePrediction{200.0, 0.0})}) {
    for (const double v : flow_speed_reference(13.9, front, 0.0, 10.0, flow)) {
      EXPECT_DOUBLE_EQ(v, 13.9);
    }
  }
}

TEST(FlowSpeedReference, AStandingQueueIsApproachedToItsFollowingGapNotStoppedShortOf) {
  // A standing car 60 m ahead: the old reference (its speed, 0, within the
  // follow range) stopped the ego some 50 m short of the queue.
  const FlowSpeedParams flow;
  const auto from_rest = flow_speed_reference(13.9, FrontVehiclePrediction{60.0, 0.0}, 0.0, 0.0, flow);
  EXPECT_NEAR(from_rest.front(), std::sqrt(2.0 * flow.approach_decel_mps2 * (60.0 - flow.d_safe_m)), 1e-9);
  // Rolled out, the reference slows the way the comfortable deceleration does.
  const auto cruising = flow_speed_reference(13.9, FrontVehiclePrediction{100.0, 0.0}, 0.0, 13.9, flow);
  EXPECT_DOUBLE_EQ(cruising.front(), 13.9);
  double s = 0.0;
  for (std::size_t i = 0; i < cruising.size(); ++i) {
    if (i > 0) {
      EXPECT_LE(cruising[i], cruising[i - 1]) << i;
    }
    const double beyond = 100.0 - flow.d_safe_m - s;
    EXPECT_NEAR(cruising[i], std::min(13.9, std::sqrt(2.0 * flow.approach_decel_mps2 * beyond)), 1e-9) << i;
    s += kHorizonDt_s * cruising[i];
  }
  EXPECT_LT(cruising.back(), 11.0);
}

TEST(FlowSpeedReference, AtTheFollowingGapItIsTheFrontVehiclesSpeed) {
  const FlowSpeedParams flow;
  const double gap = flow.d_safe_m + flow.t_gap_s * 8.0;
  for (const double v : flow_speed_reference(13.9, FrontVehiclePrediction{gap, 8.0}, 0.0, 8.0, flow)) {
    EXPECT_NEAR(v, 8.0, 1e-9);
  }
}

TEST(FlowSpeedReference, AStandingEgoDoesNotCreepUpAQueueThatClosesUp) {
  const FlowSpeedParams flow;
  const auto ref = [&](double gap_m, double ego_mps, double front_mps) {
    return flow_speed_reference(13.9, FrontVehiclePrediction{gap_m, front_mps}, 0.0, ego_mps, flow).front();
  };
  const double inside = flow.d_safe_m + flow.restart_gap_m - 1.0;
  const double beyond = flow.d_safe_m + flow.restart_gap_m + 1.0;
  EXPECT_DOUBLE_EQ(ref(inside, 0.0, 0.0), 0.0);  // both standing, the gap opened a little
  EXPECT_GT(ref(beyond, 0.0, 0.0), 3.0);         // opened far enough: move up
  EXPECT_GT(ref(inside, 2.0, 0.0), 2.0);         // still rolling: it goes on to the following gap
  EXPECT_GT(ref(inside, 0.0, 1.0), 1.0);         // the queue moves off: so does the ego
}

TEST(TimedApproach, SlowsAtItsRateToTheCrawlThatReachesTheHeldPointAsItClears) {
  TimedApproachParams timed = test::timed_approach();
  timed.decel_mps2 = 1.0;
  // 100 m in 20 s from 8 m/s: 8 -> v at 1 m/s^2, then v, where
  // v * 20 + (8 - v)^2 / 2 = 100: v = -12 + sqrt(280) = 4.73 m/s.
  const auto ref = timed_approach_reference(13.9, 8.0, HeldPoint{100.0, 20.0}, timed);
  ASSERT_TRUE(ref.has_value());
  const double crawl_mps = -12.0 + std::sqrt(280.0);
  for (std::size_t i = 0; i < ref->size(); ++i) {
    const double t = kHorizonDt_s * static_cast<double>(i);
    EXPECT_NEAR((*ref)[i], std::max(crawl_mps, 8.0 - t), 1e-9) << i;
  }
  timed.min_arrival_speed_mps = 5.0;
  EXPECT_FALSE(timed_approach_reference(13.9, 8.0, HeldPoint{100.0, 20.0}, timed));
}

TEST(TimedApproach, FromBelowTheCrawlSpeedsUpToItAndHoldsIt) {
  TimedApproachParams timed = test::timed_approach();
  timed.decel_mps2 = 1.0;
  // 100 m in 20 s from 3 m/s: v * 20 - (v - 3)^2 / 2 = 100, v = 23 - sqrt(320) = 5.11 m/s.
  const auto ref = timed_approach_reference(13.9, 3.0, HeldPoint{100.0, 20.0}, timed);
  ASSERT_TRUE(ref.has_value());
  for (double v : *ref) EXPECT_NEAR(v, 23.0 - std::sqrt(320.0), 1e-9);
}

TEST(TimedApproach, NoneWhereTheLegalSpeedArrivesNoSoonerOrNoArrivalCanBeRolling) {
  const TimedApproachParams timed = test::timed_approach();
  EXPECT_FALSE(timed_approach_reference(13.9, 10.0, HeldPoint{300.0, 10.0}, timed));  // needs 30 m/s
  EXPECT_FALSE(timed_approach_reference(13.9, 12.0, HeldPoint{50.0, 30.0}, timed));   // would stop on the way
  EXPECT_FALSE(timed_approach_reference(13.9, 8.0, HeldPoint{30.0, 20.0}, timed));    // a crawl would stop too
  EXPECT_FALSE(timed_approach_reference(13.9, 8.0, HeldPoint{100.0, 0.0}, timed));    // already clear
  EXPECT_FALSE(timed_approach_reference(13.9, 8.0, HeldPoint{-1.0, 5.0}, timed));     // already there
}

TEST(LaneKeeping, AStandingEgoMovesUpToAQueueAheadButNotIntoAGapThatOpenedALittle) {
  const FlowSpeedParams flow;
  const auto plan = [&](double gap_m) {
    LaneKeepingProblem p = test::lane_keeping_problem();
    p.v0_mps = 0.0;
    p.front = FrontVehiclePrediction{gap_m, 0.0};
    p.v_ref_mps = flow_speed_reference(13.9, p.front, 0.0, 0.0, flow);
    LaneKeepingPlanner planner;
    auto sol = planner.solve_cold(p);
    EXPECT_TRUE(sol.ok()) << sol.nlp.solver_status;
    EXPECT_TRUE(check_lane_keeping_plan(p, sol, 1e-5).empty());
    return sol;
  };
  const auto far = plan(60.0);
  ASSERT_FALSE(far.s_m.empty());
  EXPECT_GT(far.s_m.back(), 10.0);
  const auto near = plan(flow.d_safe_m + flow.restart_gap_m - 1.0);
  ASSERT_FALSE(near.s_m.empty());
  EXPECT_LT(near.s_m.back(), 0.5);
}
