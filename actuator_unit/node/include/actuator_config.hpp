#pragma once

#include <string>

#include "vil/config/config_reader.hpp"
#include "vil/control/actuator_controller.hpp"
#include "vil/safety/fail_safe.hpp"

namespace vil::actuator_node {

namespace safety = vil::safety;

struct ActuatorConfig {
  double loop_rate_hz = 100.0;
  // The loop reads the vehicle's CAN frames and publishes vehicle/state at
  // the start of each period and actuates this much later, so that a
  // command the planner computes from that vehicle/state is applied in the
  // same period (the end-to-end chain) rather than one period later.
  double actuation_offset_s = 0.0;
  // Real time: when the vehicle's dynamics frame has not arrived by the start
  // of the period (the vehicle's clock is not the unit's), the unit reads
  // again every kLateFrameRetryStep_s for up to this long and publishes
  // vehicle/state when the frame is in, rather than sending the last
  // period's frame into the chain. 0: off.
  double late_frame_retry_s = 0.0;
  std::string can_bus;
  bool auto_engage = true;
  safety::SafetyLimits limits;
  safety::StopProfileLimits stop;
  safety::LaneHoldLimits lane_hold;
  vil::control::LongitudinalParams longitudinal;
};

// Reads the `actuator` section; every limit's one default is deploy/config/actuator.yaml's.
ActuatorConfig read_actuator_config(config::ConfigReader& r);

}  // namespace vil::actuator_node
