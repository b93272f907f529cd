#pragma once

#include <array>
#include <cstdint>
#include <optional>

#include "vil/safety/e2e_check.hpp"
#include "vil/safety/vehicle_frames.hpp"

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
  kFutureTimestamp,
  kNonMonotonicTimestamp,
  kCommandUnexpectedSource,
  kCommandBadSequence,
  kCommandNotYetValid,
  kNonFiniteCommand,
  kCommandOutOfEnvelope,
  kCanReceiveTimeout,
  kCanBadCounter,
  kCanBadChecksum,
  kCanNotYetValid,
  kSpeedImplausible,
  kVehicleActuatorFault,
  kDriverBrake,
  kStreamsHealthy,
  kEngageRequest,
  kAutoEngage,
  kOperatorReset,
  kCanFrameErrorTolerated,
  kCommandErrorTolerated,
};
constexpr int kReasonCount = static_cast<int>(Reason::kCommandErrorTolerated) + 1;
bool is_fault(Reason r);

// Limits are constant data, loaded once from deploy/config/actuator.yaml
// (actuator_node::read_actuator_config), where each has its one default and
// its reason; none has a value here. Every check below is a small pure
// predicate.
struct SafetyLimits {
  std::int64_t command_timeout_ns{};
  std::int64_t heartbeat_timeout_ns{};
  std::int64_t stale_stamp_ns{};  // command older than this on arrival
  // Stamped further ahead of the unit's clock than the vehicle computers'
  // clocks can disagree: its sender's clock is wrong, and a command accepted
  // from it would make every later, correctly stamped one look out of order.
  std::int64_t future_stamp_ns{};
  // A CAN message is missing after this many of its cycle times (the DBC's).
  int can_rx_timeout_cycles{};
  // Each CAN message's end-to-end check, in steps of the loop.
  E2eLimits can_e2e{};
  int can_max_delta_counter{};
  // The control command's end-to-end check, one check per loop step.
  E2eLimits command_e2e{};
  std::uint64_t command_max_delta_sequence{};
  double accel_min_mps2{}, accel_max_mps2{};
  double curvature_abs_max_1pm{};
  double standstill_speed_mps{};
  // Vehicle speed against the mean wheel speed: apart by more than the larger
  // of these for the window, one of them is wrong (a stuck sensor, say).
  double speed_disagreement_mps{};
  double speed_disagreement_ratio{};
  std::int64_t speed_disagreement_window_ns{};
};

// Where the car is in the lane a minimal-risk stop keeps it in, as the
// planner last gave it with an accepted command.
struct LanePlace {
  double offset_m = 0.0;           // lateral, from the lane's centre (left positive)
  double heading_error_rad = 0.0;  // against the lane's direction
  double road_curvature_1pm = 0.0;
};

// A command that arrived in this step (already the newest one).
struct CommandSample {
  double accel_mps2 = 0.0;
  double curvature_1pm = 0.0;
  std::int64_t source_stamp_ns = 0;
  std::int64_t receive_ns = 0;
  LanePlace stop_lane;
  std::uint64_t sequence = 0;       // the sender's, one more for each command it sends
  bool from_planner_source = true;  // the sender named itself as the planner
};

// What the unit last accepted of the command stream (none: -1 and 0).
struct CommandHistory {
  std::int64_t stamp_ns = -1;
  std::uint64_t sequence = 0;
};

struct SafetyInputs {
  std::int64_t now_ns = 0;
  std::optional<CommandSample> command;  // arrived since the last step
  std::int64_t last_heartbeat_ns = -1;   // planner heartbeat, receive time
  bool dds_deadline_missed = false;      // command topic's DDS deadline status
  FrameReceipts frames{};                // the vehicle's CAN frames since the last step
  bool vehicle_actuator_fault = false;
  bool brake_pedal = false;
  bool engage_request = false;  // the operator's engage edge
  bool reset_request = false;   // operator's reset
  double vehicle_speed_mps = 0.0;
  std::optional<double> wheel_speed_mean_mps;  // of the four wheels; none before the first frame
};

// Each returns the fault it detects, or kNone.
// The command's values: finite and within the envelope.
Reason check_command(const CommandSample& c, const SafetyLimits& lim);
// The command as a message of the planner's stream: stamped within the
// bounds of the unit's clock, after the last accepted one, from the planner,
// its sequence number 1 to command_max_delta_sequence past the last one's.
Reason check_command_e2e(const CommandSample& c, std::int64_t now_ns, const SafetyLimits& lim,
                         const CommandHistory& last);
Reason check_command_stream(const SafetyInputs& in, const SafetyLimits& lim, std::int64_t last_command_ns);
Reason check_planner(const SafetyInputs& in, const SafetyLimits& lim);
// One step's outcome of a CAN message's end-to-end check, and the fault it
// would be: a corrupt frame or a bad counter (tolerated within the check's
// limits), or none within the timeout (a fault at once).
struct FrameCheck {
  E2eStatus status = E2eStatus::kNoNewData;
  Reason error = Reason::kNone;
};
FrameCheck check_frames(const FrameReceipt& r, std::int64_t now_ns, std::int64_t last_good_ns, std::int64_t timeout_ns);

struct SafetyStatus {
  SafetyState state = SafetyState::kInit;
  Reason reason = Reason::kNone;  // of the last transition
  bool changed = false;           // this step
  std::uint32_t transitions = 0;
  // This step's command passed every check: the one the unit applies.
  bool command_accepted = false;
  std::int64_t last_command_ns = -1;  // receive time of the last accepted command (-1 none)
};

// When the unit engages without an operator's request.
enum class AutoEngage {
  kNever,
  // The first engagement after start only (simulation); after any fault,
  // driver override or reset, authority returns on an operator's engage.
  kFirstOnly,
};

class FailSafe {
 public:
  FailSafe(const SafetyLimits& limits, AutoEngage auto_engage)
      : limits_(limits),
        auto_engage_(auto_engage),
        command_check_(limits.command_e2e),
        can_checks_{E2eCheck(limits.can_e2e), E2eCheck(limits.can_e2e), E2eCheck(limits.can_e2e),
                    E2eCheck(limits.can_e2e)} {}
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
  // The vehicle's dynamics frames can close a loop now: trusted, and the
  // newest good one within the receive timeout.
  bool sensors_trusted(std::int64_t now_ns) const;
  const E2eCheck& can_check(CanMessage m) const { return can_checks_[static_cast<std::size_t>(m)]; }
  const E2eCheck& command_check() const { return command_check_; }

 private:
  Reason first_fault(const SafetyInputs& in);
  Reason check_command_message(const SafetyInputs& in);
  Reason check_speed(const SafetyInputs& in);
  Reason check_can_messages(const SafetyInputs& in);
  std::int64_t timeout_ns(CanMessage m) const { return limits_.can_rx_timeout_cycles * cycle_time_ns(m); }
  void go(SafetyState next, Reason why);

  const SafetyLimits limits_;
  const AutoEngage auto_engage_;
  bool engaged_before_ = false;
  SafetyStatus status_;
  CommandHistory accepted_;
  E2eCheck command_check_;
  Reason last_command_error_ = Reason::kNone;
  std::int64_t speeds_apart_since_ns_ = -1;
  std::array<E2eCheck, kCanMessageCount> can_checks_;
  std::array<std::int64_t, kCanMessageCount> last_good_ns_{-1, -1, -1, -1};
  std::array<Reason, kCanMessageCount> last_error_{};
  // A check VALID with errors in its window: the first such one's error, and
  // the reason DEGRADED gives for it.
  Reason tolerated_error_ = Reason::kNone;
  Reason tolerated_as_ = Reason::kNone;
  bool feedback_trusted_ = true;
};

// Minimal-risk manoeuvre: a controlled stop with bounded deceleration and
// jerk, then standstill hold.
// No value here: deploy/config/actuator.yaml has them.
struct StopProfileLimits {
  double decel_mps2{};       // deceleration reached and held
  double jerk_mps3{};        // |da/dt| bound
  double hold_decel_mps2{};  // standstill hold of the closed-loop stop
  // While the car is farther than off_centre_m from its lane's centre, the
  // stop brakes at no more than this, leaving the steering the distance it
  // needs (from 5 m/s at 3 m/s^2 the stop is 6 m long).
  double off_centre_decel_mps2{};
  double off_centre_m{};
};

// Without trusted sensor frames (CAN silent, corrupt or stuck) the stop runs
// open loop on a speed estimate integrated from its own profile, starting at
// the last trusted speed, and brakes at the full deceleration throughout.
class MinimalRiskManeuver {
 public:
  explicit MinimalRiskManeuver(const StopProfileLimits& limits) : limits_(limits) {}
  void start(double current_accel_mps2) { accel_mps2_ = current_accel_mps2; }
  // Acceleration command for the next dt at the given (measured) speed,
  // `offset_m` from the lane's centre.
  double step(double dt_s, double speed_mps, double offset_m);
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

// No value here: deploy/config/actuator.yaml has them.
struct LaneHoldLimits {
  // An offset is corrected critically damped with this time constant (the
  // stop is short: 2.3 s from 5 m/s), over no less than the distance below.
  double correction_time_s{};
  double correction_min_length_m{};
  double lateral_accel_max_mps2{};  // the paper's lateral bound of the lane change
  double curvature_abs_max_1pm{};
  // Slower than this the car is standing: turning the wheels moves it no
  // nearer the centre, so the wheel is held straight.
  double standstill_speed_mps{};
};

// The steering of the minimal-risk stop: it dead-reckons the car's place in
// the lane from that starting place with the vehicle's own speed and yaw
// rate, and steers it back to the lane's centre, within the lateral
// acceleration bound.
class MinimalRiskSteering {
 public:
  explicit MinimalRiskSteering(const LaneHoldLimits& limits) : limits_(limits) {}
  void start(const LanePlace& place) { place_ = place; }
  // The curvature to command for the next dt, after moving the place on by
  // the last dt. Without a trusted yaw rate (nullopt: the vehicle's frames
  // are not trusted) the place cannot be dead-reckoned: the wheel is held
  // straight.
  double step(double dt_s, double speed_mps, std::optional<double> yaw_rate_radps);
  const LanePlace& place() const { return place_; }

 private:
  LaneHoldLimits limits_;
  LanePlace place_;
};

const char* to_string(SafetyState s);
const char* to_string(Reason r);

}  // namespace vil::safety
