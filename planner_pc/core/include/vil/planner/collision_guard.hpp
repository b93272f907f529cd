#pragma once

#include <vector>

#include "vil/planner/planner_core.hpp"

namespace vil::planner {

// A last line of defence in the control loop, between the 1 Hz plans: when
// a vehicle that overlaps the ego laterally is closer ahead than the ego can
// stop behind comfortably (a cut-in, a queue that stopped sooner than the
// plan assumed), it brakes at the deceleration that still stops the ego
// `margin_m` behind it, up to `max_decel_mps2`. It only ever lowers the
// commanded acceleration.
struct CollisionGuardParams {
  double margin_m = 2.0;            // bumper gap left at standstill
  double comfort_decel_mps2 = 3.0;  // the guard stays silent while the plan needs no more than this
  double max_decel_mps2 = 6.0;
  double ego_length_m = kEgoLengthM;
  double ego_width_m = 1.8;
  double lane_width_m = 3.5;
};

struct GuardDecision {
  double accel_mps2 = 0.0;
  bool intervened = false;
};

GuardDecision guard_acceleration(const CollisionGuardParams& p, const EgoObservation& ego,
                                 const std::vector<ObservedVehicle>& vehicles, double planned_accel_mps2);

}  // namespace vil::planner
