#pragma once

#include <cstdint>
#include <optional>

namespace vil::safety {

// The actuator unit's fail-safe logic (paper Sec. V-A: "a fail-safe logic
// that provides safety features"). Everything starts at "no": authority is
// granted only on an engage request while every check passes, and withdrawn
// by any fault (latched until an operator reset) or by the driver's brake.
enum class SafetyState { kInit, kReady, kEngaged, kDegraded, kFailsafe, kManual };

// Why a transition happened. Faults first, then the non-fault reasons.
enum class Reason {
  kNone,
  kCommandTimeout,
  kDeadlineMissed,
  kPlannerHeartbeatLost,
  kStaleTimestamp,
  kNonMonotonicTimestamp,
  kNonFiniteCommand,
  kCommandOutOfEnvelope,
  kCanReceiveTimeout,
  kCanBadCounter,
  kCanBadChecksum,
  kSpeedImplausible,
  kVehicleActuatorFault,
  kDriverBrake,
  kStreamsHealthy,
  kEngageRequest,
  kOperatorReset,
  kCanFrameErrorTolerated,
};
constexpr int kReasonCount = static_cast<int>(Reason::kCanFrameErrorTolerated) + 1;
bool is_fault(Reason r);

// Limits are constant data; every check below is a small pure predicate.
struct SafetyLimits {
  std::int64_t command_timeout_ns = 200'000'000;
  std::int64_t heartbeat_timeout_ns = 1'500'000'000;
  std::int64_t stale_stamp_ns = 300'000'000;  // command older than this on arrival
  std::int64_t can_rx_timeout_ns = 50'000'000;
  std::int64_t degraded_window_ns = 1'000'000'000;  // a second CAN frame error within it: FAILSAFE
  double accel_min_mps2 = -8.0, accel_max_mps2 = 4.0;
  double curvature_abs_max_1pm = 0.2;
  double standstill_speed_mps = 0.1;
  // Vehicle speed against the mean wheel speed: apart by more than the larger
  // of these for the window, one of them is wrong (a stuck sensor, say).
  double speed_disagreement_mps = 1.0;
  double speed_disagreement_ratio = 0.15;
  std::int64_t speed_disagreement_window_ns = 100'000'000;
};

// A command that arrived in this step (already the newest one).
struct CommandSample {
  double accel_mps2 = 0.0;
  double curvature_1pm = 0.0;
  std::int64_t source_stamp_ns = 0;
};

struct SafetyInputs {
  std::int64_t now_ns = 0;
  std::optional<CommandSample> command;     // arrived since the last step
  std::int64_t last_command_ns = -1;        // receive time of the last valid command (-1 none)
  std::int64_t last_heartbeat_ns = -1;      // planner heartbeat, receive time
  bool dds_deadline_missed = false;         // command topic's DDS deadline status
  std::int64_t last_vehicle_frame_ns = -1;  // last valid sensor frame from CAN
  bool can_bad_counter = false;             // a frame with a bad alive counter arrived
  bool can_bad_checksum = false;
  bool vehicle_actuator_fault = false;
  bool brake_pedal = false;
  bool engage_request = false;  // operator's engage edge
  bool reset_request = false;   // operator's reset
  double vehicle_speed_mps = 0.0;
  std::optional<double> wheel_speed_mean_mps;  // of the four wheels; none before the first frame
};

// Each returns the fault it detects, or kNone.
Reason check_command(const SafetyInputs& in, const SafetyLimits& lim, std::int64_t previous_stamp_ns);
Reason check_command_stream(const SafetyInputs& in, const SafetyLimits& lim);
Reason check_planner(const SafetyInputs& in, const SafetyLimits& lim);
Reason check_can(const SafetyInputs& in, const SafetyLimits& lim);

struct SafetyStatus {
  SafetyState state = SafetyState::kInit;
  Reason reason = Reason::kNone;  // of the last transition
  bool changed = false;           // this step
  std::uint32_t transitions = 0;
};

class FailSafe {
 public:
  explicit FailSafe(const SafetyLimits& limits) : limits_(limits) {}
  const SafetyStatus& step(const SafetyInputs& in);
  const SafetyStatus& status() const { return status_; }
  // Vehicle commands are applied only in these states.
  bool has_authority() const {
    return status_.state == SafetyState::kEngaged || status_.state == SafetyState::kDegraded;
  }
  // False from a FAILSAFE on a sensor-side CAN fault (silence, corrupt
  // frames, an implausible speed) until the operator reset: frames that
  // failed once (late, stuck) are not fit to close the stop's loop on.
  bool feedback_trusted() const { return feedback_trusted_; }

 private:
  Reason first_fault(const SafetyInputs& in);
  Reason check_speed(const SafetyInputs& in);
  void go(SafetyState next, Reason why);

  SafetyLimits limits_;
  SafetyStatus status_;
  std::int64_t previous_stamp_ns_ = -1;
  std::int64_t degraded_since_ns_ = -1;
  std::int64_t speeds_apart_since_ns_ = -1;
  bool feedback_trusted_ = true;
};

// Minimal-risk manoeuvre: a controlled stop with bounded deceleration and
// jerk, then standstill hold.
struct StopProfileLimits {
  double decel_mps2 = 3.0;       // deceleration reached and held
  double jerk_mps3 = 5.0;        // |da/dt| bound
  double hold_decel_mps2 = 1.0;  // standstill hold of the closed-loop stop
};

// Without trusted sensor frames (CAN silent, corrupt or stuck) the stop runs
// open loop on a speed estimate integrated from its own profile, starting at
// the last trusted speed, and brakes at the full deceleration throughout.
class MinimalRiskManeuver {
 public:
  explicit MinimalRiskManeuver(const StopProfileLimits& limits) : limits_(limits) {}
  void start(double current_accel_mps2) { accel_mps2_ = current_accel_mps2; }
  // Acceleration command for the next dt at the given (measured) speed.
  double step(double dt_s, double speed_mps);
  // The last trusted speed, while the sensors are trusted.
  void track(double speed_mps) { speed_estimate_mps_ = speed_mps; }
  // Acceleration command for the next dt on the speed estimate.
  double step_open_loop(double dt_s);
  double speed_estimate_mps() const { return speed_estimate_mps_; }

 private:
  double ramp_to(double target_mps2, double dt_s);

  StopProfileLimits limits_;
  double accel_mps2_ = 0.0;
  double speed_estimate_mps_ = 0.0;
};

const char* to_string(SafetyState s);
const char* to_string(Reason r);

}  // namespace vil::safety
