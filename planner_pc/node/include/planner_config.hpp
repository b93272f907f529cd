#pragma once

#include "vil/config/config_reader.hpp"
#include "vil/planner/planner_core.hpp"

namespace vil::planner_node {

namespace vp = vil::planner;

struct PlannerConfig {
  double planner_rate_hz = 1.0;
  double control_rate_hz = 20.0;
  vp::PlannerCoreParams core;
  vp::TrackingMpcParams mpc;
};

PlannerConfig read_planner_config(vil::config::ConfigReader& r);

}  // namespace vil::planner_node
