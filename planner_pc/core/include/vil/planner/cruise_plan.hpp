#pragma once

#include <array>

namespace vil::planner {

constexpr int kHorizonSteps = 50;     // paper: 50 waypoints
constexpr double kHorizonDt_s = 0.1;  // paper: 0.1 s apart

struct EgoState {
  double s_m = 0.0;
  double speed_mps = 0.0;
  int lane_index = 0;
};

struct PlanPoint {
  double t_s = 0.0;
  double s_m = 0.0;
  double speed_mps = 0.0;
  double accel_mps2 = 0.0;
};

using SpeedPlan = std::array<PlanPoint, kHorizonSteps>;

struct CruiseLimits {
  double accel_max_mps2 = 1.5;
  double decel_max_mps2 = 2.0;
};

// Placeholder speed plan until the Ipopt lane-keeping planner (issue 3):
// accelerate or brake at bounded rate toward v_ref and hold it.
SpeedPlan plan_cruise(const EgoState& ego, double v_ref_mps, const CruiseLimits& limits);

// Acceleration that tracks the plan at time t_s after its start: the plan's
// feedforward plus proportional feedback on the speed error.
double track_plan_accel(const SpeedPlan& plan, double t_s, double speed_mps, double speed_gain_1ps);

}  // namespace vil::planner
