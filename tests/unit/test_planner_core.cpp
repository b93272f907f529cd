#include <gtest/gtest.h>

#include "planner_test_params.hpp"
#include "vil/planner/planner_core.hpp"

using namespace vil::planner;

namespace {

PlannerInputs approaching_red(double queue_gap_m) {
  PlannerInputs in;
  in.time_s = 10.0;
  in.ego = EgoObservation{0.0, 10.0, 0.0, 0.0, 0, 0.0, 0.0};
  in.signals.push_back(ObservedSignal{120.0, {0, 1}, LightPhase::kRed, 12.0, std::nullopt, {}});
  if (queue_gap_m > 0.0) {
    in.vehicles.push_back(ObservedVehicle{0, queue_gap_m, 0.0, 0.0, 4.6, 1.8});  // standing queue tail
  }
  return in;
}

PlannerCoreParams params(Strategy s) {
  return test::planner_core(s);
}

PlannerCoreParams shared_lane_params(Strategy s) {
  auto p = params(s);
  p.selector.blocked_queue_rule = true;
  p.selector.left_turner_blocks = true;
  return p;
}

}  // namespace

TEST(PlannerCore, BaselineStopsAtARedLightItCannotPass) {
  PlannerCore core(params(Strategy::kBaseline));
  auto in = approaching_red(0.0);
  in.signals[0].remaining_s = 40.0;  // still red when the ego arrives: NONPASS
  const auto out = core.plan(in);
  ASSERT_EQ(out.planner, PlannerUsed::kLaneKeeping) << out.solver_status;
  EXPECT_EQ(out.decision.rule, TargetRule::kSelectorDisabled);
  EXPECT_EQ(out.decision.c_pass, CPass::kNonPass);
  ASSERT_EQ(out.trajectory.size(), 50u);
  for (const auto& p : out.trajectory) {
    EXPECT_LE(p.s_m, 120.0 + 1e-4);
  }
}

TEST(PlannerCore, APlanStartsWithTheAccelerationBeingApplied) {
  // u_k in the model's terms (torque_for_nm: no road load) is kept for the
  // first step, so the tracking MPC's first feedforward continues a gentle
  // slow-down instead of pushing (which would start a hybrid's engine).
  for (const auto s : {Strategy::kBaseline, Strategy::kEnergyOnly}) {
    const auto p = params(s);
    PlannerCore core(p);
    PlannerInputs in;
    in.time_s = 10.0;
    in.ego = EgoObservation{0.0, 9.0, 0.0, 0.0, 0, p.vehicle.torque_for_nm(-0.08), 0.0};
    in.vehicles.push_back(ObservedVehicle{0, 40.0, 0.0, 7.0, 4.6, 1.8});
    const auto out = core.plan(in);
    ASSERT_EQ(out.planner, PlannerUsed::kLaneKeeping) << out.solver_status;
    EXPECT_NEAR(out.trajectory.front().accel_mps2, -0.08, 1e-9);
    EXPECT_NEAR(out.trajectory[1].speed_mps, 9.0 - 0.08 * kHorizonDt_s, 1e-6);
  }
}

TEST(PlannerCore, EnergyAwareLaneKeepingTimesItsArrivalAtARedLineOnlyWithTheTimedApproach) {
  // 150 m from a red line with 15 s of red left: at the legal speed the ego
  // would arrive 4 s early and wait; timed, it slows at 0.67 m/s^2 to
  // 1.95 + sqrt(1.95^2 - 144 + 201) = 9.75 m/s and arrives rolling.
  const auto plan_end_mps = [](Strategy s, bool timed_approach) {
    auto p = params(s);
    p.timed_approach = timed_approach;
    PlannerCore core(p);
    PlannerInputs in;
    in.time_s = 10.0;
    in.ego = EgoObservation{0.0, 12.0, 0.0, 0.0, 0, 0.0, 0.0};
    in.signals.push_back(ObservedSignal{150.0, {0, 1}, LightPhase::kRed, 15.0, std::nullopt, {}});
    const auto out = core.plan(in);
    EXPECT_EQ(out.planner, PlannerUsed::kLaneKeeping) << out.solver_status;
    return out.trajectory.back().speed_mps;
  };
  const double timed_mps = plan_end_mps(Strategy::kEnergyOnly, true);
  EXPECT_LT(timed_mps, 11.5);
  EXPECT_GT(timed_mps, 8.0);
  EXPECT_GT(plan_end_mps(Strategy::kEnergyOnly, false), 12.0);
  EXPECT_GT(plan_end_mps(Strategy::kBaseline, true), 12.0);  // the baseline has no energy term: the paper's
}

TEST(PlannerCore, UnderTheTimedApproachALaneChangeThatPassesOnlyAtTheCrawlIsNotMade) {
  // Red for 20 s more at 200 m; lane 0 queues from the line back to 150 m,
  // lane 1 is free; the ego in lane 0 at 6 m/s. At 6 m/s lane 1 arrives after
  // the red (33 s) and passes while lane 0's tail starts too late: the
  // paper's selector changes lanes. At lane 0's flow speed (the legal
  // 13.9 m/s) neither lane passes: under the timed approach it keeps its lane.
  PlannerInputs in;
  in.time_s = 10.0;
  in.ego = EgoObservation{0.0, 6.0, 0.0, 0.0, 0, 0.0, 0.0};
  in.signals.push_back(ObservedSignal{200.0, {0, 1}, LightPhase::kRed, 20.0, std::nullopt, {}});
  for (double s_m = 200.0; s_m >= 150.0; s_m -= 7.5) {
    in.vehicles.push_back(ObservedVehicle{0, s_m, 0.0, 0.0, 4.6, 1.8});
  }
  const auto decision = [&in](Strategy s, bool timed_approach) {
    auto p = params(s);
    p.timed_approach = timed_approach;
    PlannerCore core(p);
    return core.plan(in).decision;
  };
  const auto paper = decision(Strategy::kProposed, false);
  EXPECT_EQ(paper.target_lane, 1) << to_string(paper.rule);
  EXPECT_EQ(paper.lanes[1].c_pass, CPass::kPass);
  const auto timed = decision(Strategy::kProposed, true);
  EXPECT_EQ(timed.rule, TargetRule::kCrawlOnlyPassKeep) << to_string(timed.rule);
  EXPECT_EQ(timed.target_lane, 0);
  EXPECT_FALSE(timed.lane_change);
  EXPECT_EQ(timed.c_pass, CPass::kNonPass);  // its own lane as judged at its speed: held behind the queue
  EXPECT_EQ(decision(Strategy::kSelectorOnly, true).target_lane, 1);  // no energy term, no timed approach
}

namespace {

// A red light 250 m ahead with 20 s left, a standing queue from the line back
// to 160 m (12 at 7.5 m), and a car at 8 m/s 100 m ahead that joins it.
PlannerInputs behind_a_queue_at_red() {
  PlannerInputs in;
  in.time_s = 10.0;
  in.ego = EgoObservation{0.0, 12.0, 0.0, 0.0, 0, 0.0, 0.0};
  in.signals.push_back(ObservedSignal{250.0, {0, 1}, LightPhase::kRed, 20.0, std::nullopt, {}});
  for (double s_m = 250.0; s_m >= 160.0; s_m -= 7.5) {
    in.vehicles.push_back(ObservedVehicle{0, s_m, 0.0, 0.0, 4.6, 1.8});
  }
  in.vehicles.push_back(ObservedVehicle{0, 100.0, 0.0, 8.0, 4.6, 1.8});
  in.vehicles.push_back(ObservedVehicle{1, 60.0, 0.0, 13.0, 4.6, 1.8});  // another lane: not in the queue
  return in;
}

}  // namespace

TEST(PlannerCore, TheTimedApproachToAQueueAtRedAimsForItsSlotAsTheStartWaveReachesIt) {
  // The car ahead will stand at 152.5 m, the ego 10 m (d_safe) behind it;
  // the start wave reaches that slot 0.09 s/m * 97.5 m after the green, and
  // it is clear 2 s later: 142.5 m in 30.8 s, at 1 m/s^2 from 12 m/s to a
  // crawl of -18.775 + sqrt(18.775^2 - 144 + 285) = 3.44 m/s. At the horizon's
  // end (5 s) the reference is 12 - 5 = 7 m/s.
  auto p = params(Strategy::kEnergyOnly);
  p.timed_approach = true;
  p.timed.decel_mps2 = 1.0;  // at 0.67 the crawl would be 2.4 m/s, too slow to be worth it
  PlannerCore core(p);
  const auto timed = core.plan(behind_a_queue_at_red());
  ASSERT_EQ(timed.planner, PlannerUsed::kLaneKeeping) << timed.solver_status;
  EXPECT_NEAR(timed.trajectory.back().speed_mps, 7.0, 1.0);
  p.timed_approach = false;
  const auto untimed = PlannerCore(p).plan(behind_a_queue_at_red());
  EXPECT_GT(untimed.trajectory.back().speed_mps, 9.0);
}

TEST(PlannerCore, ProposedChangesLaneAwayFromAQueueAtRed) {
  PlannerCore core(params(Strategy::kProposed));
  const auto out = core.plan(approaching_red(95.0));
  EXPECT_EQ(out.decision.target_lane, 1);
  EXPECT_TRUE(out.decision.lane_change);
  ASSERT_EQ(out.planner, PlannerUsed::kLaneChange) << out.solver_status;
  EXPECT_EQ(out.target_lane, 1);
  EXPECT_TRUE(core.lane_change_active());
  EXPECT_GT(out.trajectory.back().e_y_m, 3.0);
  // Re-planned from the present state on the next plan: the same manoeuvre continues from where the car is.
  auto next = approaching_red(95.0);
  next.time_s += 1.0;
  next.ego.s_m = out.trajectory[10].s_m;
  next.ego.e_y_m = out.trajectory[10].e_y_m;
  const auto later = core.plan(next);
  EXPECT_EQ(later.planner, PlannerUsed::kLaneChange);
  EXPECT_NEAR(later.trajectory.front().e_y_m, out.trajectory[10].e_y_m, 1e-6);
}

// map/route says lane 1 ends within the change's way (a two-lane stretch
// narrowing to one): the change the selector asks for is not started.
TEST(PlannerCore, NoLaneChangeStartsTowardALaneTheRoadDoesNotHaveAlongIt) {
  PlannerCore core(params(Strategy::kProposed));
  auto in = approaching_red(95.0);
  in.lanes_ahead = 1;
  const auto out = core.plan(in);
  EXPECT_TRUE(out.decision.lane_change);
  EXPECT_NE(out.planner, PlannerUsed::kLaneChange);
  EXPECT_EQ(out.target_lane, 0);
  EXPECT_NE(out.solver_status.find("no lane 1"), std::string::npos) << out.solver_status;
  EXPECT_FALSE(core.lane_change_active());
  in.lanes_ahead = 2;
  EXPECT_EQ(PlannerCore(params(Strategy::kProposed)).plan(in).planner, PlannerUsed::kLaneChange);
}

TEST(PlannerCore, NoNewLaneChangeStartsBelowTheMinimumSpeed) {
  PlannerCore core(params(Strategy::kProposed));
  auto in = approaching_red(95.0);
  in.ego.speed_mps = 3.0;  // crawling
  const auto out = core.plan(in);
  EXPECT_TRUE(out.decision.lane_change);  // the selector still prefers the other lane
  EXPECT_EQ(out.planner, PlannerUsed::kLaneKeeping) << out.solver_status;
  EXPECT_FALSE(out.lane_change_failed);
  EXPECT_EQ(out.target_lane, 0);
  EXPECT_FALSE(core.lane_change_active());
}

TEST(PlannerCore, BlockedTargetLaneFallsBackToLaneKeepingAndReportsIt) {
  auto paper = params(Strategy::kProposed);
  paper.lane_change.gap_approach_lookahead_s =
      0.0;  // no approach to the gap behind the platoon: the paper's lane change
  PlannerCore core(paper);
  auto in = approaching_red(95.0);
  for (int k = -8; k <= 14; ++k) {
    in.vehicles.push_back(ObservedVehicle{1, 5.5 * k, 0.0, 10.0, 4.6, 1.8});
  }
  in.vehicles.push_back(ObservedVehicle{1, 100.0, 0.0, 10.0, 4.6, 1.8});
  const auto out = core.plan(in);
  if (out.decision.lane_change) {
    EXPECT_TRUE(out.lane_change_failed);
    EXPECT_EQ(out.planner, PlannerUsed::kLaneKeepingBackup) << out.solver_status;
    EXPECT_NE(out.solver_status.find("no free space"), std::string::npos) << out.solver_status;
  } else {
    ADD_FAILURE() << "expected the selector to ask for the blocked lane";
  }
  EXPECT_EQ(out.target_lane, 0);
}

TEST(PlannerCore, StrategiesParseByName) {
  EXPECT_EQ(parse_strategy("proposed"), Strategy::kProposed);
  EXPECT_EQ(parse_strategy("baseline"), Strategy::kBaseline);
  EXPECT_EQ(parse_strategy("selector_only"), Strategy::kSelectorOnly);
  EXPECT_EQ(parse_strategy("energy_only"), Strategy::kEnergyOnly);
  EXPECT_FALSE(parse_strategy("greedy"));
}

TEST(PlannerCore, MpcReferenceIsSampledFromThePlan) {
  std::vector<PlanPoint2> plan;
  for (int i = 0; i < 50; ++i) {
    plan.push_back({0.1 * i, 10.0 * 0.1 * i, 0.0, 0.0, 0.01, 10.0, 0.0});
  }
  TrackingMpcParams mp = test::tracking_mpc();
  const auto r = sample_for_mpc(plan, 1.0, mp);
  ASSERT_EQ(r.s_m.size(), static_cast<std::size_t>(mp.horizon + 1));
  EXPECT_NEAR(r.s_m[0], 10.0, 1e-9);
  EXPECT_NEAR(r.s_m[2], 11.0, 1e-9);
  EXPECT_NEAR(r.kappa_1pm[0], 0.01, 1e-12);
}

TEST(PlannerCore, ACarTooCloseToStopForGivesAFullBrakingLaneKeepingPlan) {
  PlannerCore core(params(Strategy::kProposed));
  PlannerInputs in;
  in.time_s = 1.0;
  in.ego = EgoObservation{0.0, 12.0, 0.0, 0.0, 0, 0.0, 0.0};
  in.vehicles.push_back(ObservedVehicle{0, 3.0, 0.0, 0.0, 4.6, 1.8});  // standing car 3 m ahead
  const auto out = core.plan(in);
  ASSERT_EQ(out.planner, PlannerUsed::kLaneKeeping) << out.solver_status;
  ASSERT_EQ(out.trajectory.size(), 50u);
  EXPECT_LT(out.trajectory[2].accel_mps2, -3.9);
  EXPECT_LT(out.trajectory[5].speed_mps, 12.0 - 3.0);
}

TEST(PlannerCore, ALaneKeepingSolveThatFailsGivesAnEmergencyStopPlan) {
  auto p = params(Strategy::kProposed);
  p.nlp.max_iterations = 1;
  PlannerCore core(p);
  PlannerInputs in;
  in.time_s = 1.0;
  in.ego = EgoObservation{0.0, 12.0, 0.0, 0.0, 0, 0.0, 0.0};
  in.vehicles.push_back(ObservedVehicle{0, 40.0, 0.0, 0.0, 4.6, 1.8});
  const auto out = core.plan(in);
  ASSERT_EQ(out.planner, PlannerUsed::kEmergencyStop) << out.solver_status;
  EXPECT_NE(out.solver_status.find("Maximum_Iterations_Exceeded"), std::string::npos) << out.solver_status;
  ASSERT_EQ(out.trajectory.size(), 50u);
  EXPECT_LT(out.trajectory.front().accel_mps2, -3.9);
  EXPECT_EQ(out.trajectory.back().speed_mps, 0.0);
}

namespace {

// Ego in lane 1 at 10 m/s, 120 m before a light; in lane 1 a car stands 2 m
// before the line, lane 0 is free.
PlannerInputs head_standing_at_the_line(double time_s, LightPhase phase) {
  PlannerInputs in;
  in.time_s = time_s;
  in.ego = EgoObservation{0.0, 10.0, 0.0, 0.0, 1, 0.0, 0.0};
  in.signals.push_back(ObservedSignal{120.0, {0, 1}, phase, 25.0, std::nullopt, {}});
  in.vehicles.push_back(ObservedVehicle{1, 118.0, 0.0, 0.0, 4.6, 1.8});
  return in;
}

ArrivalCase lane_1_case(const PlannerOutput& out) {
  return out.decision.lanes.at(1).arrival_case;
}

}  // namespace

TEST(PlannerCore, TracksTheGreenOnsetForTheBlockedQueueRule) {
  PlannerCore core(shared_lane_params(Strategy::kSelectorOnly));
  EXPECT_EQ(lane_1_case(core.plan(head_standing_at_the_line(10.0, LightPhase::kRed))), ArrivalCase::kQueue);
  // Green from t = 11 s: a head standing 2 s later is the start-up, 5 s later a block.
  EXPECT_NE(lane_1_case(core.plan(head_standing_at_the_line(11.0, LightPhase::kGreen))), ArrivalCase::kBlockedQueue);
  EXPECT_NE(lane_1_case(core.plan(head_standing_at_the_line(13.0, LightPhase::kGreen))), ArrivalCase::kBlockedQueue);
  const auto out = core.plan(head_standing_at_the_line(16.0, LightPhase::kGreen));
  EXPECT_EQ(lane_1_case(out), ArrivalCase::kBlockedQueue);
  EXPECT_EQ(out.decision.target_lane, 0);
}

TEST(PlannerCore, AGreenFirstSeenIsTakenToStartThenAndASnapshotMayGiveItsAge) {
  PlannerCore core(shared_lane_params(Strategy::kSelectorOnly));
  EXPECT_NE(lane_1_case(core.plan(head_standing_at_the_line(10.0, LightPhase::kGreen))), ArrivalCase::kBlockedQueue);
  EXPECT_NE(lane_1_case(core.plan(head_standing_at_the_line(12.0, LightPhase::kGreen))), ArrivalCase::kBlockedQueue);
  EXPECT_EQ(lane_1_case(core.plan(head_standing_at_the_line(14.5, LightPhase::kGreen))), ArrivalCase::kBlockedQueue);
  PlannerCore fresh(shared_lane_params(Strategy::kSelectorOnly));
  auto snapshot = head_standing_at_the_line(10.0, LightPhase::kGreen);
  snapshot.signals[0].green_elapsed_s = 6.0;
  EXPECT_EQ(lane_1_case(fresh.plan(snapshot)), ArrivalCase::kBlockedQueue);
}

TEST(PlannerCore, OnlyALeftIndicatorAheadBeforeTheLineMarksTheLaneAsWaitingBehindATurner) {
  PlannerCore core(shared_lane_params(Strategy::kSelectorOnly));
  for (const auto signal : {TurnSignal::kLeft, TurnSignal::kRight, TurnSignal::kNone}) {
    auto in = head_standing_at_the_line(10.0, LightPhase::kGreen);
    in.vehicles.front().speed_mps = 6.0;
    in.vehicles.front().s_m = 60.0;
    in.vehicles.front().turn_signal = signal;
    const bool waits = lane_1_case(core.plan(in)) == ArrivalCase::kBehindLeftTurner;
    EXPECT_EQ(waits, signal == TurnSignal::kLeft) << static_cast<int>(signal);
  }
}

TEST(PlannerCore, ALaneChangeStartsOnlyOnceConsecutivePlansAskForIt) {
  auto p = params(Strategy::kProposed);
  p.lane_change.confirm_plans = 2;
  PlannerCore core(p);
  auto in = approaching_red(95.0);
  const auto first = core.plan(in);
  EXPECT_TRUE(first.decision.lane_change);
  EXPECT_EQ(first.planner, PlannerUsed::kLaneKeeping) << first.solver_status;
  EXPECT_FALSE(first.lane_change_failed);
  EXPECT_FALSE(core.lane_change_active());
  // A plan in between that asks for no change starts the count again.
  auto clear = approaching_red(0.0);
  clear.time_s = 11.0;
  EXPECT_FALSE(core.plan(clear).decision.lane_change);
  in.time_s = 12.0;
  EXPECT_EQ(core.plan(in).planner, PlannerUsed::kLaneKeeping);
  in.time_s = 13.0;
  const auto confirmed = core.plan(in);
  EXPECT_EQ(confirmed.planner, PlannerUsed::kLaneChange) << confirmed.solver_status;
  EXPECT_TRUE(core.lane_change_active());
}

namespace {

// A lane change towards lane 1 has begun; the next plan sees no reason for it
// any more (the queue in lane 0 is gone), with the ego `e_y_m` off its lane's centre.
PlannerOutput called_off_at(double e_y_m, bool abandon) {
  auto p = params(Strategy::kProposed);
  p.lane_change.abandon_called_off = abandon;
  PlannerCore core(p);
  const auto started = core.plan(approaching_red(95.0));
  EXPECT_EQ(started.planner, PlannerUsed::kLaneChange) << started.solver_status;
  auto next = approaching_red(0.0);
  next.time_s = 11.0;
  next.ego.s_m = 10.0;
  next.ego.e_y_m = e_y_m;
  return core.plan(next);
}

}  // namespace

TEST(PlannerCore, ALaneChangeCalledOffNearTheLaneCentreIsAbandoned) {
  const auto out = called_off_at(0.3, true);
  EXPECT_FALSE(out.decision.lane_change);
  EXPECT_EQ(out.planner, PlannerUsed::kLaneKeeping) << out.solver_status;
  EXPECT_EQ(out.target_lane, 0);
  for (const auto& pt : out.trajectory) {
    EXPECT_DOUBLE_EQ(pt.e_y_m, 0.0);  // back to the lane centre
  }
}

TEST(PlannerCore, ALaneChangeCalledOffFurtherOutOrByThePapersRuleIsFollowedThrough) {
  for (const auto& [e_y_m, abandon] : {std::pair{1.0, true}, std::pair{0.3, false}}) {
    const auto out = called_off_at(e_y_m, abandon);
    EXPECT_EQ(out.planner, PlannerUsed::kLaneChange) << e_y_m << " " << abandon << ": " << out.solver_status;
    EXPECT_EQ(out.target_lane, 1);
  }
}

TEST(PlannerCore, AVehicleBehindInTheTargetLaneIsNotCreditedWithItsBraking) {
  // The ego brakes behind a queue in lane 0; in lane 1 a car just behind it
  // at 10 m/s brakes lightly. Taken at its braking it would be predicted to
  // stop within the horizon, which leaves room to merge in front of it.
  PlannerCore core(params(Strategy::kProposed));
  auto in = approaching_red(95.0);
  in.ego.speed_mps = 8.6;
  ObservedVehicle behind{1, -4.5, 0.0, 10.0, 4.6, 1.8};
  behind.accel_mps2 = -2.0;
  in.vehicles.push_back(behind);
  const auto out = core.plan(in);
  ASSERT_TRUE(out.decision.lane_change);
  ASSERT_EQ(out.planner, PlannerUsed::kLaneChange) << out.solver_status;  // behind it
  for (const auto& pt : out.trajectory) {
    if (pt.e_y_m < 1.75) continue;
    // In lane 1 the ego stays behind where the car gets at constant speed.
    EXPECT_LT(pt.s_m, -4.5 + 10.0 * pt.t_s - 4.6) << "t = " << pt.t_s;
  }
}

TEST(PlannerCore, NoLaneChangeStartsWhosePlanCrawlsBetweenTheLanes) {
  // Lane 0 ends in a standing queue (NONPASS); lane 1 moves at a crawl, so it
  // arrives after the red (PASS). The only gap in lane 1 is between two
  // crawling cars: the lane change would brake to their speed while the ego
  // is still between the lanes.
  PlannerCore core(params(Strategy::kProposed));
  auto in = approaching_red(40.0);
  in.ego.speed_mps = 6.0;
  in.vehicles.push_back(ObservedVehicle{1, 8.0, 0.0, 1.5, 4.6, 1.8});
  in.vehicles.push_back(ObservedVehicle{1, 30.0, 0.0, 1.5, 4.6, 1.8});
  in.signals[0].remaining_s = 60.0;
  const auto out = core.plan(in);
  ASSERT_TRUE(out.decision.lane_change);
  ASSERT_EQ(out.decision.target_lane, 1);
  EXPECT_TRUE(out.lane_change_failed);
  EXPECT_EQ(out.planner, PlannerUsed::kLaneKeepingBackup) << out.solver_status;
  EXPECT_NE(out.solver_status.find("lane_change.min_speed_mps"), std::string::npos) << out.solver_status;
  EXPECT_FALSE(core.lane_change_active());
  // Without the floor the same plan is taken.
  auto no_floor = params(Strategy::kProposed);
  no_floor.lane_change.min_speed_mps = 0.0;
  PlannerCore paper(no_floor);
  EXPECT_EQ(paper.plan(in).planner, PlannerUsed::kLaneChange);
}

TEST(PlannerCore, AVehicleBehindInTheTargetLaneIsPredictedToKeepAccelerating) {
  // As above, but the car just behind in lane 1 is slower and accelerating:
  // at constant speed it would fall back and leave room in front of it.
  PlannerCore core(params(Strategy::kProposed));
  auto in = approaching_red(95.0);
  in.ego.speed_mps = 8.6;
  ObservedVehicle behind{1, -4.5, 0.0, 7.2, 4.6, 1.8};
  behind.accel_mps2 = 2.5;
  in.vehicles.push_back(behind);
  const auto out = core.plan(in);
  ASSERT_TRUE(out.decision.lane_change);
  ASSERT_EQ(out.planner, PlannerUsed::kLaneChange) << out.solver_status;  // behind it
  SurroundingVehicleState predicted{-4.5, 3.5, 7.2, 4.6, 1.8, 2.5, 13.9};
  for (const auto& pt : out.trajectory) {
    if (pt.e_y_m < 1.75) continue;
    EXPECT_LT(pt.s_m, predicted_s_m(predicted, pt.t_s) - 4.6) << "t = " << pt.t_s;
  }
}

TEST(PlannerCore, AVehicleBehindAcceleratesOnlyUpToItsLeadersSpeed) {
  PlannerInputs in;
  in.ego.s_m = 100.0;
  in.ego.speed_mps = 8.0;
  in.ego.lane_index = 0;
  const ObservedVehicle rear{1, 90.0, 0.0, 7.0, 4.6, 1.8};
  EXPECT_DOUBLE_EQ(rear_vehicle_speed_cap_mps(in, rear, 13.9), 13.9) << "no leader: the speed limit";
  in.vehicles = {ObservedVehicle{1, 140.0, 0.0, 12.0, 4.6, 1.8}, ObservedVehicle{1, 120.0, 0.0, 9.0, 4.6, 1.8}};
  EXPECT_DOUBLE_EQ(rear_vehicle_speed_cap_mps(in, rear, 13.9), 9.0) << "the nearest vehicle ahead in its lane";
  in.vehicles[1].speed_mps = 5.0;
  EXPECT_DOUBLE_EQ(rear_vehicle_speed_cap_mps(in, rear, 13.9), 7.0) << "a slower leader: its own speed";
  in.vehicles[1].speed_mps = 20.0;
  EXPECT_DOUBLE_EQ(rear_vehicle_speed_cap_mps(in, rear, 13.9), 13.9) << "never above the limit";
  const ObservedVehicle own_lane{0, 90.0, 0.0, 7.0, 4.6, 1.8};
  EXPECT_DOUBLE_EQ(rear_vehicle_speed_cap_mps(in, own_lane, 13.9), 8.0) << "behind the ego: the ego leads it";
  in.vehicles.push_back(ObservedVehicle{0, 95.0, 0.0, 10.0, 4.6, 1.8});
  EXPECT_DOUBLE_EQ(rear_vehicle_speed_cap_mps(in, own_lane, 13.9), 10.0) << "a vehicle between them leads it";
}

TEST(PlannerCore, TheSpatsNextGreenBoundsAPassAtRedOnlyWithTheNextGreenWindowRule) {
  PlannerInputs in;
  in.time_s = 10.0;
  in.ego = EgoObservation{0.0, 10.0, 0.0, 0.0, 0, 0.0, 0.0};
  // Red for 20 s, then 27 s of green: the free road's arrival at 60 s falls in the red after it.
  in.signals.push_back(ObservedSignal{
      600.0, {0, 1}, LightPhase::kRed, 20.0, std::nullopt, {{LightPhase::kGreen, 27.0}, {LightPhase::kYellow, 3.0}}});
  auto p = params(Strategy::kSelectorOnly);
  EXPECT_EQ(PlannerCore(p).plan(in).decision.lanes.at(0).c_pass, CPass::kPass);
  p.selector.next_green_window = true;
  const auto with_rule = PlannerCore(p).plan(in).decision.lanes.at(0);
  EXPECT_EQ(with_rule.c_pass, CPass::kNonPass);
  EXPECT_EQ(with_rule.arrival_case, ArrivalCase::kAfterTheNextGreen);
  in.signals[0].next_phases.front().duration_s = 45.0;  // ends at 65 s
  EXPECT_EQ(PlannerCore(p).plan(in).decision.lanes.at(0).c_pass, CPass::kPass);
}

namespace {

// A truck ahead in the ego's lane; in the left lane, three cars at the ego's
// speed, 12 m apart (no gap long enough), the first just ahead of the ego; a
// green light far ahead. The selector asks for the left lane.
PlannerInputs behind_a_truck_beside_a_platoon() {
  PlannerInputs in;
  in.time_s = 10.0;
  in.ego = EgoObservation{0.0, 10.0, 0.0, 0.0, 0, 0.0, 0.0};
  in.signals.push_back(ObservedSignal{400.0, {0, 1}, LightPhase::kGreen, 60.0, std::nullopt, {}});
  in.vehicles.push_back(ObservedVehicle{0, 40.0, 0.0, 6.0, 12.0, 2.5});
  for (const double s : {4.0, -8.0, -20.0}) in.vehicles.push_back(ObservedVehicle{1, s, 0.0, 10.0, 4.6, 1.8});
  return in;
}

void advance(PlannerInputs& in, const PlannerOutput& plan, double lane_width_m) {
  const auto& next = plan.trajectory[10];  // one second on
  in.time_s += 1.0;
  in.ego.s_m = next.s_m;
  in.ego.speed_mps = next.speed_mps;
  in.ego.e_y_m = next.e_y_m;
  in.ego.e_psi_rad = next.heading_rad;
  if (in.ego.e_y_m > 0.5 * lane_width_m) {
    in.ego.lane_index += 1;
    in.ego.e_y_m -= lane_width_m;
  }
  for (auto& v : in.vehicles) v.s_m += v.speed_mps;
}

}  // namespace

TEST(PlannerCore, WithNoGapInTheHorizonTheEgoSlowsTowardOneAndChangesLaneBehindTheMovingCars) {
  auto paper = params(Strategy::kProposed);
  paper.lane_change.gap_approach_lookahead_s = 0.0;
  PlannerCore gives_up(paper);
  const auto failed = gives_up.plan(behind_a_truck_beside_a_platoon());
  ASSERT_TRUE(failed.decision.lane_change);
  EXPECT_EQ(failed.planner, PlannerUsed::kLaneKeepingBackup) << failed.solver_status;

  PlannerCore core(params(Strategy::kProposed));
  auto in = behind_a_truck_beside_a_platoon();
  const auto first = core.plan(in);
  ASSERT_TRUE(first.decision.lane_change);
  EXPECT_EQ(first.planner, PlannerUsed::kLaneKeeping) << first.solver_status;
  EXPECT_FALSE(first.lane_change_failed);
  EXPECT_NE(first.solver_status.find("approaching a gap in lane 1"), std::string::npos) << first.solver_status;
  EXPECT_LT(first.trajectory.back().speed_mps, failed.trajectory.back().speed_mps - 0.5)
      << "it slows to drop behind the cars, more than following the truck would";
  advance(in, first, 3.5);
  int cycles = 1;
  auto out = core.plan(in);
  for (; cycles < 16 && in.ego.lane_index == 0; ++cycles) {
    ASSERT_NE(out.planner, PlannerUsed::kLaneKeepingBackup) << "cycle " << cycles << ": " << out.solver_status;
    advance(in, out, 3.5);
    out = core.plan(in);
  }
  ASSERT_EQ(in.ego.lane_index, 1) << "in the left lane within " << cycles << " s";
  const double last_car_s = in.vehicles.back().s_m;
  EXPECT_LT(in.ego.s_m, last_car_s) << "behind the last of the cars";
  for (; cycles < 20 && out.lane_change_outcome == LaneChangeOutcome::kNone; ++cycles) {
    advance(in, out, 3.5);
    out = core.plan(in);
  }
  EXPECT_EQ(out.lane_change_outcome, LaneChangeOutcome::kCompleted) << out.solver_status;
  EXPECT_TRUE(out.lane_change_committed);
}

namespace {

// The first point of a plan at least e_y_m left of its lane's centre (the plan's size if none is).
std::size_t first_point_past(const std::vector<PlanPoint2>& plan, double e_y_m) {
  std::size_t k = 0;
  while (k < plan.size() && plan[k].e_y_m < e_y_m) ++k;
  return k;
}

}  // namespace

TEST(PlannerCore, ALaneChangeOverTheLineWhoseReplanFailsGoesOnIntoTheTargetLane) {
  PlannerCore core(params(Strategy::kProposed));
  const auto started = core.plan(approaching_red(95.0));
  ASSERT_EQ(started.planner, PlannerUsed::kLaneChange) << started.solver_status;
  const std::size_t over = first_point_past(started.trajectory, 1.2);
  ASSERT_LT(over, 40u) << "the plan crosses within 4 s";
  auto next = approaching_red(95.0);
  next.time_s += static_cast<double>(over) * kHorizonDt_s;
  next.ego.s_m = started.trajectory[over].s_m;
  next.ego.e_y_m = started.trajectory[over].e_y_m;
  next.ego.e_psi_rad = started.trajectory[over].heading_rad;
  // A car that has just turned in behind, in the lane the ego is leaving, faster and already beside its rear.
  next.vehicles.push_back(ObservedVehicle{0, next.ego.s_m - 3.0, 0.0, 16.0, 4.6, 1.8});
  const auto held = core.plan(next);
  EXPECT_EQ(held.planner, PlannerUsed::kLaneChange) << held.solver_status;
  EXPECT_NE(held.solver_status.find("over the line"), std::string::npos) << held.solver_status;
  EXPECT_EQ(held.target_lane, 1);
  EXPECT_TRUE(core.lane_change_active());
  ASSERT_EQ(held.trajectory.size(), static_cast<std::size_t>(kHorizonSteps));
  EXPECT_NEAR(held.trajectory.front().e_y_m, next.ego.e_y_m, 0.05);
  for (const auto& pt : held.trajectory) EXPECT_GE(pt.e_y_m, next.ego.e_y_m - 0.05) << "never back toward lane 0";
  EXPECT_NEAR(held.trajectory.back().e_y_m, 3.5, 0.3) << "it ends in lane 1";

  // Not yet over the line, the same failure falls back to the own lane, as before.
  PlannerCore early(params(Strategy::kProposed));
  ASSERT_EQ(early.plan(approaching_red(95.0)).planner, PlannerUsed::kLaneChange);
  auto near_centre = next;
  near_centre.ego.s_m = started.trajectory[2].s_m;
  near_centre.ego.e_y_m = started.trajectory[2].e_y_m;
  near_centre.ego.e_psi_rad = started.trajectory[2].heading_rad;
  near_centre.time_s = 10.0 + 2 * kHorizonDt_s;
  near_centre.vehicles.back().s_m = near_centre.ego.s_m - 3.0;
  const auto back = early.plan(near_centre);
  EXPECT_EQ(back.planner, PlannerUsed::kLaneKeepingBackup) << back.solver_status;
  EXPECT_EQ(back.target_lane, 0);

  // Near the centre but swinging out: a second on, its heading has taken it over the line.
  PlannerCore swinging(params(Strategy::kProposed));
  ASSERT_EQ(swinging.plan(approaching_red(95.0)).planner, PlannerUsed::kLaneChange);
  near_centre.ego.e_psi_rad = 0.15;
  EXPECT_NE(swinging.plan(near_centre).solver_status.find("over the line"), std::string::npos);
}

TEST(PlannerCore, NoLaneChangeStartsThatTheCarBehindInTheTargetLaneCouldFollowOnlyByBrakingHard) {
  // Lane 1's car behind at 11 m/s against the ego's 10, still behind it at the horizon's end: by UN R157
  // it needs 1 * 0.4 + 1^2 / (2 * 3) + 10 * 1 = 10.6 m bumper to bumper.
  for (const auto& [behind_m, starts] : {std::pair{12.0, false}, std::pair{25.0, true}}) {
    PlannerCore core(params(Strategy::kProposed));
    auto in = approaching_red(95.0);
    in.vehicles.push_back(ObservedVehicle{1, -behind_m, 0.0, 11.0, 4.6, 1.8});
    const auto out = core.plan(in);
    ASSERT_TRUE(out.decision.lane_change);
    EXPECT_EQ(out.planner == PlannerUsed::kLaneChange, starts) << behind_m << " m: " << out.solver_status;
    EXPECT_EQ(out.solver_status.find("nearer than it could brake for") != std::string::npos, !starts)
        << out.solver_status;
    EXPECT_EQ(core.lane_change_active(), starts);
  }
}

TEST(PlannerCore, AStopKeepsTheCarInTheLaneItsCentreWillBeInASecondOn) {
  const RoadGeometry road = test::two_lane_road();
  const auto own = stop_lane_place({0.0, 10.0, 1.0, 0.05, 0}, road, 1.0);
  EXPECT_EQ(own.lane_index, 0);
  EXPECT_DOUBLE_EQ(own.offset_m, 1.0);
  const auto target = stop_lane_place({0.0, 10.0, 1.0, 0.1, 0}, road, 1.0);  // 1 + 10 sin 0.1 = 2.0 m out
  EXPECT_EQ(target.lane_index, 1);
  EXPECT_DOUBLE_EQ(target.offset_m, 1.0 - 3.5);
  EXPECT_DOUBLE_EQ(target.heading_rad, 0.1);
  EXPECT_EQ(stop_lane_place({0.0, 10.0, -1.0, -0.2, 0}, road, 1.0).lane_index, 0) << "no lane right of lane 0";
}

TEST(PlannerCore, ALaneChangeAcrossTheLineStaysInItsTargetLaneAroundACarStoppingThere) {
  // Seed 8 at demand 0.6 (lane planner): just across into the target lane at
  // 8.6 m/s, a car braking 18 m ahead there; in the lane left behind a queue
  // moving off, a car 9 m ahead at 3.3 m/s.
  PlannerCore core(params(Strategy::kProposed));
  const auto started = core.plan(approaching_red(95.0));
  ASSERT_EQ(started.planner, PlannerUsed::kLaneChange) << started.solver_status;
  const std::size_t across = first_point_past(started.trajectory, 2.3);
  ASSERT_LT(across, started.trajectory.size());
  auto next = approaching_red(0.0);
  const auto& at = started.trajectory[across];
  next.time_s += static_cast<double>(across) * kHorizonDt_s;
  next.signals.front().phase = LightPhase::kGreen;
  next.signals.front().stop_line_s_m = at.s_m + 300.0;
  next.ego = EgoObservation{at.s_m, 8.6, -1.1, -0.09, 1, 0.0, 0.0};
  next.vehicles = {ObservedVehicle{1, at.s_m + 18.5, 0.0, 4.5, 4.6, 1.8, -2.9, TurnSignal::kNone},
                   ObservedVehicle{0, at.s_m + 8.6, 0.0, 3.3, 4.6, 1.8, 0.1, TurnSignal::kNone},
                   ObservedVehicle{0, at.s_m + 19.3, 0.0, 2.7, 4.6, 1.8, -0.4, TurnSignal::kNone}};
  const auto out = core.plan(next);
  for (const auto& pt : out.trajectory) {
    EXPECT_GE(pt.e_y_m, -1.75 - 0.05) << out.solver_status << ": back into lane 0 at t = " << pt.t_s << " s";
  }
}
