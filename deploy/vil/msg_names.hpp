#pragma once

// Names of message enums as operators read them.
#include "actuator.h"
#include "spat.h"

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

inline const char* phase_name(vil::msg::SignalPhase phase) {
  switch (phase) {
    case vil::msg::PHASE_RED: return "RED";
    case vil::msg::PHASE_YELLOW: return "YELLOW";
    case vil::msg::PHASE_GREEN: return "GREEN";
    default: return "UNKNOWN";
  }
}

inline const char* phase_name(const vil::msg::SignalState& s) {
  return s.available() ? phase_name(s.phase()) : "UNKNOWN";
}

}  // namespace vil::front
