#include "vil/actuator/command_monitor.hpp"

#include <cmath>

namespace vil::actuator {

CommandVerdict CommandMonitor::on_command(const CommandSample& command, std::int64_t now_ns) {
  if (!std::isfinite(command.accel_mps2) || !std::isfinite(command.curvature_1pm)) {
    return CommandVerdict::kNotFinite;
  }
  if (command.accel_mps2 < envelope_.accel_min_mps2 || command.accel_mps2 > envelope_.accel_max_mps2 ||
      std::fabs(command.curvature_1pm) > envelope_.curvature_abs_max_1pm) {
    return CommandVerdict::kOutOfEnvelope;
  }
  if (now_ns - command.source_stamp_ns > envelope_.timeout_ns) {
    return CommandVerdict::kStale;
  }
  last_ = command;
  last_accepted_ns_ = now_ns;
  have_command_ = true;
  return CommandVerdict::kAccepted;
}

bool CommandMonitor::update(std::int64_t now_ns) {
  const bool fresh = have_command_ && now_ns - last_accepted_ns_ <= envelope_.timeout_ns;
  const MonitorState next = fresh ? MonitorState::kReady : MonitorState::kInit;
  if (next == state_) {
    return false;
  }
  state_ = next;
  reason_ = fresh ? "valid command stream" : "command timeout";
  return true;
}

}  // namespace vil::actuator
