#include "vil/safety/fail_safe.hpp"

#include <algorithm>
#include <cmath>

namespace vil::safety {

bool is_fault(Reason r) {
  return r != Reason::kNone && static_cast<int>(r) <= static_cast<int>(Reason::kVehicleActuatorFault);
}

Reason check_command(const CommandSample& c, const SafetyLimits& lim) {
  if (!std::isfinite(c.accel_mps2) || !std::isfinite(c.curvature_1pm)) return Reason::kNonFiniteCommand;
  if (c.accel_mps2 < lim.accel_min_mps2 || c.accel_mps2 > lim.accel_max_mps2 ||
      std::fabs(c.curvature_1pm) > lim.curvature_abs_max_1pm)
    return Reason::kCommandOutOfEnvelope;
  return Reason::kNone;
}

Reason check_command_e2e(const CommandSample& c, std::int64_t now_ns, const SafetyLimits& lim,
                         const CommandHistory& last) {
  if (now_ns - c.source_stamp_ns > lim.stale_stamp_ns) return Reason::kStaleTimestamp;
  if (c.source_stamp_ns - now_ns > lim.future_stamp_ns) return Reason::kFutureTimestamp;
  if (last.stamp_ns >= 0 && c.source_stamp_ns <= last.stamp_ns) return Reason::kNonMonotonicTimestamp;
  if (!c.from_planner_source) return Reason::kCommandUnexpectedSource;
  const bool in_step = c.sequence > last.sequence && c.sequence - last.sequence <= lim.command_max_delta_sequence;
  if (last.stamp_ns >= 0 && !in_step) return Reason::kCommandBadSequence;
  return Reason::kNone;
}

Reason check_command_stream(const SafetyInputs& in, const SafetyLimits& lim, std::int64_t last_command_ns) {
  if (in.dds_deadline_missed) return Reason::kDeadlineMissed;
  if (last_command_ns < 0 || in.now_ns - last_command_ns > lim.command_timeout_ns) return Reason::kCommandTimeout;
  return Reason::kNone;
}

Reason check_planner(const SafetyInputs& in, const SafetyLimits& lim) {
  const bool lost = in.last_heartbeat_ns < 0 || in.now_ns - in.last_heartbeat_ns > lim.heartbeat_timeout_ns;
  return lost ? Reason::kPlannerHeartbeatLost : Reason::kNone;
}

FrameCheck check_frames(const FrameReceipt& r, std::int64_t now_ns, std::int64_t last_good_ns,
                        std::int64_t timeout_ns) {
  // Checked first: a bad frame must not hide that no good one came in time.
  if (r.good == 0 && last_good_ns >= 0 && now_ns - last_good_ns > timeout_ns)
    return {E2eStatus::kError, Reason::kCanReceiveTimeout};
  if (r.bad_checksum > 0) return {E2eStatus::kError, Reason::kCanBadChecksum};
  if (r.bad_counter > 0) return {E2eStatus::kError, Reason::kCanBadCounter};
  if (r.good > 0) return {E2eStatus::kOk, Reason::kNone};
  return {};
}

Reason FailSafe::check_can_messages(const SafetyInputs& in) {
  Reason fault = Reason::kNone;
  for (const CanMessage m : kCanMessages) {
    const auto i = static_cast<std::size_t>(m);
    const FrameReceipt& r = in.frames[i];
    if (r.last_good_ns >= 0) last_good_ns_[i] = r.last_good_ns;
    const FrameCheck c = check_frames(r, in.now_ns, last_good_ns_[i], timeout_ns(m));
    if (c.error != Reason::kNone) last_error_[i] = c.error;
    const E2eState state = can_checks_[i].update(c.status);
    if (c.error == Reason::kCanReceiveTimeout) {
      // A missing message is a fault at once: its values are as old as the timeout.
      if (fault == Reason::kNone) fault = c.error;
    } else if (state == E2eState::kValid) {
      if (tolerated_error_ == Reason::kNone && can_checks_[i].error_count() > 0) {
        tolerated_error_ = last_error_[i];
        tolerated_as_ = Reason::kCanFrameErrorTolerated;
      }
    } else if (fault == Reason::kNone) {
      fault = state == E2eState::kInvalid ? last_error_[i] : Reason::kCanNotYetValid;
    }
  }
  return fault;
}

bool FailSafe::sensors_trusted(std::int64_t now_ns) const {
  const auto i = static_cast<std::size_t>(CanMessage::kVehicleDynamics);
  return feedback_trusted_ && last_good_ns_[i] >= 0 &&
         now_ns - last_good_ns_[i] <= timeout_ns(CanMessage::kVehicleDynamics);
}

Reason FailSafe::check_speed(const SafetyInputs& in) {
  if (!in.wheel_speed_mean_mps) return Reason::kNone;
  const double wheels = *in.wheel_speed_mean_mps;
  const double bound = std::max(limits_.speed_disagreement_mps,
                                limits_.speed_disagreement_ratio * std::max(in.vehicle_speed_mps, wheels));
  if (std::fabs(in.vehicle_speed_mps - wheels) <= bound) {
    speeds_apart_since_ns_ = -1;
    return Reason::kNone;
  }
  if (speeds_apart_since_ns_ < 0) speeds_apart_since_ns_ = in.now_ns;
  return in.now_ns - speeds_apart_since_ns_ >= limits_.speed_disagreement_window_ns ? Reason::kSpeedImplausible
                                                                                    : Reason::kNone;
}

Reason FailSafe::check_command_message(const SafetyInputs& in) {
  status_.command_accepted = false;
  if (!in.command) {
    command_check_.update(E2eStatus::kNoNewData);
  } else {
    const Reason content = check_command(*in.command, limits_);
    if (content != Reason::kNone) return content;
    const Reason transport = check_command_e2e(*in.command, in.now_ns, limits_, accepted_);
    if (transport != Reason::kNone) last_command_error_ = transport;
    command_check_.update(transport == Reason::kNone ? E2eStatus::kOk : E2eStatus::kError);
    status_.command_accepted = transport == Reason::kNone;
  }
  if (status_.command_accepted) {
    accepted_ = {in.command->source_stamp_ns, in.command->sequence};
    status_.last_command_ns = in.command->receive_ns;
  }
  switch (command_check_.state()) {
    case E2eState::kNoData: return Reason::kNone;  // the command timeout's to judge
    case E2eState::kInit: return Reason::kCommandNotYetValid;
    case E2eState::kInvalid: return last_command_error_;
    case E2eState::kValid: break;
  }
  // The command's is the first check of a step (first_fault): nothing is tolerated before it.
  if (command_check_.error_count() > 0) {
    tolerated_error_ = last_command_error_;
    tolerated_as_ = Reason::kCommandErrorTolerated;
  }
  return Reason::kNone;
}

Reason FailSafe::first_fault(const SafetyInputs& in) {
  tolerated_error_ = Reason::kNone;
  const Reason command = check_command_message(in);
  const Reason vehicle = in.vehicle_actuator_fault ? Reason::kVehicleActuatorFault : Reason::kNone;
  for (const Reason r : {command, check_command_stream(in, limits_, status_.last_command_ns),
                         check_planner(in, limits_), vehicle, check_can_messages(in), check_speed(in)}) {
    if (r != Reason::kNone) return r;
  }
  return Reason::kNone;
}

void FailSafe::go(SafetyState next, Reason why) {
  status_.changed = next != status_.state;
  if (status_.changed) {
    status_.state = next;
    status_.reason = why;
    ++status_.transitions;
  }
  const bool sensor_fault = why == Reason::kCanReceiveTimeout || why == Reason::kCanBadCounter ||
                            why == Reason::kCanBadChecksum || why == Reason::kSpeedImplausible;
  if (next == SafetyState::kFailsafe && sensor_fault) feedback_trusted_ = false;
  if (why == Reason::kOperatorReset) {
    feedback_trusted_ = true;
    accepted_ = {};  // the operator starts a new command stream: a restarted planner counts from 1
  }
}

const SafetyStatus& FailSafe::step(const SafetyInputs& in) {
  status_.changed = false;
  const Reason fault = first_fault(in);
  const bool auto_engage = auto_engage_ == AutoEngage::kFirstOnly && !engaged_before_;
  // Without authority errors are not tolerated: authority is granted on clean checks only.
  const Reason not_ready = fault != Reason::kNone ? fault : tolerated_error_;
  switch (status_.state) {
    case SafetyState::kInit:
      // No authority: faults are not latched, the unit just waits for healthy streams.
      if (not_ready == Reason::kNone) go(SafetyState::kReady, Reason::kStreamsHealthy);
      break;
    case SafetyState::kReady:
      if (not_ready != Reason::kNone) {
        go(SafetyState::kInit, not_ready);
      } else if ((in.engage_request || auto_engage) && !in.brake_pedal) {
        engaged_before_ = true;
        go(SafetyState::kEngaged, in.engage_request ? Reason::kEngageRequest : Reason::kAutoEngage);
      }
      break;
    case SafetyState::kEngaged:
    case SafetyState::kDegraded:
      if (in.brake_pedal) {
        go(SafetyState::kManual, Reason::kDriverBrake);
      } else if (fault != Reason::kNone) {
        go(SafetyState::kFailsafe, fault);
      } else if (tolerated_error_ != Reason::kNone) {
        // Errors the end-to-end checks tolerate (the last good values held): authority kept.
        go(SafetyState::kDegraded, tolerated_as_);
      } else {
        go(SafetyState::kEngaged, Reason::kStreamsHealthy);
      }
      break;
    case SafetyState::kFailsafe:
      // Latched until an operator reset at standstill.
      if (in.reset_request && in.vehicle_speed_mps < limits_.standstill_speed_mps) {
        go(SafetyState::kInit, Reason::kOperatorReset);
      }
      break;
    case SafetyState::kManual:
      if (in.reset_request && !in.brake_pedal) go(SafetyState::kInit, Reason::kOperatorReset);
      break;
  }
  return status_;
}

double MinimalRiskManeuver::step(double dt_s, double speed_mps, double offset_m) {
  const double decel = std::fabs(offset_m) > limits_.off_centre_m ? limits_.off_centre_decel_mps2 : limits_.decel_mps2;
  // Near standstill, ease off so the stop itself stays within the jerk bound.
  const double target =
      speed_mps > 0.05 ? std::max(-decel, -std::sqrt(2.0 * limits_.jerk_mps3 * speed_mps)) : -limits_.hold_decel_mps2;
  return ramp_to(target, dt_s);
}

double MinimalRiskManeuver::step_open_loop(double dt_s) {
  // The estimate's standstill is not the vehicle's: a sensor that stuck before it was caught left a last
  // trusted speed below the true one. So the stop brakes at its full deceleration to the end and holds
  // there; at standstill that is only brake pressure.
  const double a = ramp_to(-limits_.decel_mps2, dt_s);
  speed_estimate_mps_ = std::max(0.0, speed_estimate_mps_ + a * dt_s);
  return a;
}

double MinimalRiskManeuver::ramp_to(double target_mps2, double dt_s) {
  const double max_step = limits_.jerk_mps3 * dt_s;
  accel_mps2_ += std::clamp(target_mps2 - accel_mps2_, -max_step, max_step);
  return accel_mps2_;
}

double MinimalRiskSteering::step(double dt_s, double speed_mps, std::optional<double> yaw_rate_radps) {
  if (!yaw_rate_radps) return 0.0;
  place_.heading_error_rad += (*yaw_rate_radps - speed_mps * place_.road_curvature_1pm) * dt_s;
  place_.offset_m += speed_mps * std::sin(place_.heading_error_rad) * dt_s;
  if (speed_mps < limits_.standstill_speed_mps) return 0.0;
  const double length_m = std::max(limits_.correction_min_length_m, speed_mps * limits_.correction_time_s);
  const double k_offset = 1.0 / (length_m * length_m);
  const double k_heading = 2.0 / length_m;
  const double wanted = place_.road_curvature_1pm - k_offset * place_.offset_m - k_heading * place_.heading_error_rad;
  const double bound =
      std::min(limits_.curvature_abs_max_1pm, limits_.lateral_accel_max_mps2 / std::max(speed_mps * speed_mps, 1e-3));
  return std::clamp(wanted, -bound, bound);
}

const char* to_string(SafetyState s) {
  switch (s) {
    case SafetyState::kInit: return "INIT";
    case SafetyState::kReady: return "READY";
    case SafetyState::kEngaged: return "ENGAGED";
    case SafetyState::kDegraded: return "DEGRADED";
    case SafetyState::kFailsafe: return "FAILSAFE";
    case SafetyState::kManual: return "MANUAL";
  }
  return "?";
}

const char* to_string(Reason r) {
  switch (r) {
    case Reason::kNone: return "none";
    case Reason::kCommandTimeout: return "control command timeout";
    case Reason::kDeadlineMissed: return "control command DDS deadline missed";
    case Reason::kPlannerHeartbeatLost: return "planner heartbeat lost";
    case Reason::kStaleTimestamp: return "stale command timestamp";
    case Reason::kFutureTimestamp: return "command stamped in the future";
    case Reason::kNonMonotonicTimestamp: return "non-monotonic command timestamp";
    case Reason::kCommandUnexpectedSource: return "command from an unexpected source";
    case Reason::kCommandBadSequence: return "command sequence number out of step";
    case Reason::kCommandNotYetValid: return "control command not yet valid";
    case Reason::kNonFiniteCommand: return "NaN or infinite command";
    case Reason::kCommandOutOfEnvelope: return "command out of envelope";
    case Reason::kCanReceiveTimeout: return "CAN receive timeout";
    case Reason::kCanBadCounter: return "CAN bad alive counter";
    case Reason::kCanBadChecksum: return "CAN bad checksum";
    case Reason::kCanNotYetValid: return "CAN message not yet received or not yet valid";
    case Reason::kSpeedImplausible: return "vehicle speed implausible";
    case Reason::kVehicleActuatorFault: return "vehicle actuator fault";
    case Reason::kDriverBrake: return "driver brake override";
    case Reason::kStreamsHealthy: return "all streams healthy";
    case Reason::kEngageRequest: return "engage request";
    case Reason::kAutoEngage: return "first engagement, automatic (auto_engage)";
    case Reason::kOperatorReset: return "operator reset";
    case Reason::kCanFrameErrorTolerated: return "CAN frame errors within the end-to-end check's tolerance";
    case Reason::kCommandErrorTolerated: return "control command errors within the end-to-end check's tolerance";
  }
  return "?";
}

}  // namespace vil::safety
