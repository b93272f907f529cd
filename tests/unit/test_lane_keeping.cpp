#include <gtest/gtest.h>

#include <cmath>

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
  LaneKeepingProblem p;
  p.s0_m = 0.0;
  p.v0_mps = sc.v0_mps;
  p.torque0_nm = sc.torque0_nm;
  p.v_max_mps = sc.v_legal_mps;
  p.front = sc.front;
  p.v_ref_mps = flow_speed_reference(sc.v_legal_mps, sc.front, 0.0, 150.0);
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
  EXPECT_LT(sol.v_mps.back(), 3.0);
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
  next.v_ref_mps = flow_speed_reference(13.9, next.front, next.s0_m, 150.0);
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
  LaneKeepingProblem p;
  p.v0_mps = 0.0;
  p.torque0_nm = -3000.0;  // the actuator unit still holds the brake
  p.v_ref_mps = flow_speed_reference(13.9, std::nullopt, 0.0, 150.0);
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
