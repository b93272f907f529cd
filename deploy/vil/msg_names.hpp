#pragma once

// Names of message enums as operators read them.
#include "actuator.h"

namespace vil::front {

inline const char* actuator_state_name(vil::msg::ActuatorState s) {
  switch (s) {
    case vil::msg::ACTUATOR_INIT: return "INIT";
    case vil::msg::ACTUATOR_READY: return "READY";
    case vil::msg::ACTUATOR_ENGAGED: return "ENGAGED";
    case vil::msg::ACTUATOR_DEGRADED: return "DEGRADED";
    case vil::msg::ACTUATOR_FAILSAFE: return "FAILSAFE";
    case vil::msg::ACTUATOR_MANUAL: return "MANUAL";
  }
  return "?";
}

}  // namespace vil::front
