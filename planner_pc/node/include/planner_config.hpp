#pragma once

#include "vil/config/config_reader.hpp"
#include "vil/planner/planner_core.hpp"
#include "vil/planner/road_profile.hpp"

namespace vil::planner_node {

namespace vp = vil::planner;

struct PlannerConfig {
  double planner_rate_hz{};
  double control_rate_hz{};
  // Real time: the tracking MPC runs on the arrival of vehicle/state (at
  // most at control_rate_hz) so its command meets the actuator unit's
  // period; `clock` runs it on its own clock. Lockstep always uses the clock.
  bool mpc_on_vehicle_state{};
  vp::PlannerCoreParams core;
  vp::TrackingMpcParams mpc;
  vp::CurveSpeedParams curves;
};

PlannerConfig read_planner_config(vil::config::ConfigReader& r);

}  // namespace vil::planner_node
