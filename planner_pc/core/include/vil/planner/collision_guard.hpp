#pragma once

#include <vector>

#include "vil/planner/planner_core.hpp"

namespace vil::planner {

// A last line of defence in the control loop, between the 1 Hz plans: when
// a vehicle that overlaps the ego laterally is closer ahead than the ego can
// stop behind comfortably (a cut-in, a queue that stopped sooner than the
// plan assumed, a leader braking hard), it brakes at the deceleration that
// still stops the ego `margin_m` behind it, up to `max_decel_mps2`. A
// braking leader is predicted to keep its deceleration until it stands. It
// only ever lowers the commanded acceleration.
//
// A vehicle counts when it overlaps the ego laterally at the time the ego
// would reach it, on the ego's plan: a car standing in the lane a lane
// change is leaving does not brake the ego that will be out of it by then,
// and a car in the lane it is entering does.
struct CollisionGuardParams {
  // Bumper gap left at standstill: above the twin's collision threshold
  // (SUMO registers a collision below the follower's minGap, 2.5 m).
  double margin_m = 3.0;
  double leader_braking_mps2 = 0.5;  // a leader decelerating harder than this is predicted to stop
  double comfort_decel_mps2 = 3.0;   // the guard stays silent while the plan needs no more than this
  double max_decel_mps2 = 6.0;
  double ego_length_m = kEgoLengthM;
  double ego_width_m = 1.8;
  double lane_width_m = 3.5;
};

// The ego's plan across the road, read from `elapsed_s` on: points' e_y
// about `lane_index`'s centre. The ego is predicted to keep its present
// offset from the plan. Without points, its present place is used.
struct GuardLateralPlan {
  const std::vector<PlanPoint2>* points = nullptr;
  int lane_index = 0;
  double elapsed_s = 0.0;
};

struct GuardDecision {
  double accel_mps2 = 0.0;
  bool intervened = false;
};

GuardDecision guard_acceleration(const CollisionGuardParams& p, const EgoObservation& ego,
                                 const std::vector<ObservedVehicle>& vehicles, double planned_accel_mps2,
                                 const GuardLateralPlan& plan = {});

}  // namespace vil::planner
