#pragma once

// The planner parameters the unit tests are written against. What
// planner.yaml sets has no value in the planner's code: these are the
// tests' inputs, the paper's rules with the limits the tests were designed
// for. The shipped planner.yaml differs from them in
// lane_keeping.energy_per_kj (3), selector.lane_change_margin_s (2),
// selector.keep_right and lane_change.abandon_called_off (true).

#include "vil/planner/planner_core.hpp"

namespace vil::planner::test {

inline RoadGeometry two_lane_road() {
  return {2, 3.5, 13.9};
}

inline EnergyModel paper_energy() {
  return {4.47, 1522.23};
}

inline LaneKeepingWeights lane_keeping_weights() {
  return {1.0, 10.0, 1.0};
}

inline TimedApproachParams timed_approach() {
  return {3.0, 0.67, 0.09, 2.0};
}

// UN Regulation 157, 5.2.6.5: 0.4 s, 3 m/s^2, 1 s.
inline RearGapRule un_r157_rear_gap() {
  return {0.4, 3.0, 1.0};
}

inline LaneChangeParams lane_change() {
  LaneChangeParams p;
  p.d_min_m = 1.0;
  p.min_speed_mps = 5.0;
  p.gap_approach_lookahead_s = 15.0;
  p.heading_max_rad = 0.25;
  p.rear_gap = un_r157_rear_gap();
  p.commit_lookahead_s = 1.0;
  p.confirm_plans = 1;
  return p;
}

inline LanePlannerParams lane_planner() {
  LanePlannerParams p;
  p.lights = 3;
  p.time_weight_j_per_s = 4000.0;
  p.lane_change_cost_j = 60000.0;
  p.keep_right_cost_j = 30000.0;
  p.engine_restart_j = 42600.0;
  p.times_arrival = true;
  p.left_turners_block = true;
  return p;
}

inline TrackingMpcParams tracking_mpc() {
  TrackingMpcParams p;
  p.accel_min_mps2 = -4.0;
  p.accel_max_mps2 = 2.0;
  return p;
}

// A lane-keeping problem with the weights and the energy model above; the rest as the test sets it.
inline LaneKeepingProblem lane_keeping_problem() {
  LaneKeepingProblem p;
  p.weights = lane_keeping_weights();
  p.energy = paper_energy();
  return p;
}

inline PlannerCoreParams planner_core(Strategy strategy) {
  PlannerCoreParams p;
  p.strategy = strategy;
  p.road = two_lane_road();
  p.lane_keeping = lane_keeping_weights();
  p.t_gap_s = 1.5;
  p.d_safe_m = 10.0;
  p.queue_restart_gap_m = 5.0;
  p.timed = timed_approach();
  p.lane_planner = lane_planner();
  p.lane_change = lane_change();
  p.energy = paper_energy();
  return p;
}

}  // namespace vil::planner::test
