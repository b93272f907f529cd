#pragma once

// The verdict of one fault-injection drill (issue 9), from what its
// recording shows: a pure core, no SQLite, no DDS, no clock.

#include <cstdint>
#include <string>
#include <vector>

namespace vil::front {

enum class DrillResponse {
  kFailsafe,         // the actuator unit reaches FAILSAFE and the vehicle stops
  kStaysEngaged,     // the fault is absorbed: the actuator unit never leaves ENGAGED
  kSpatUnavailable,  // the actual light's SPaT goes unavailable; the actuator unit stays ENGAGED
};

struct DrillExpectation {
  DrillResponse response = DrillResponse::kFailsafe;
  std::vector<std::string> reasons;  // kFailsafe: the transition's reason is one of these
  double detection_bound_s = 0.0;    // fault -> response
  bool vehicle_observable = true;    // false when the fault takes the twin (and the vehicle) away
  // kFailsafe: the minimal-risk stop's bounds (configuration) and the margin allowed on them.
  double decel_mps2 = 3.0, jerk_mps3 = 5.0;
  double decel_margin = 1.2, jerk_margin = 1.6;
  // kFailsafe: the stop ends at most this far from its lane's centre (< 0: not judged).
  double max_standstill_offset_m = -1.0;
  bool spat_stays_available = false;  // the actual light's SPaT never goes unavailable
  std::uint64_t min_rejected_packets = 0;
  // The recovery action: an operator's reset, then (when `operator_engages`)
  // an engage. READY after the reset, never ENGAGED before the engage (no
  // reset hands authority back by itself), ENGAGED after it.
  bool recovery = false;
  bool operator_engages = true;
  double recovery_bound_s = 0.0;  // reset -> ENGAGED (or READY, without an engage)
  // A process cut off from the recorder by the fault itself: gaps in its
  // streams after the fault are the fault, not a loss (a partition).
  std::string cut_off_source;
};

struct StatusSample {
  std::int64_t t_ns = 0;
  std::string state;  // "ENGAGED", "FAILSAFE", ...
  std::string reason;
};

struct MotionSample {
  std::int64_t t_ns = 0;
  double speed_mps = 0.0, accel_mps2 = 0.0;
  double lane_offset_m = 0.0;  // from the centre of the lane the car is in
};

struct SpatSample {
  std::int64_t t_ns = 0;
  bool available = true;
};

struct StreamSample {  // one recorded sample: which stream, its sequence number and stamp
  std::string stream;  // "topic from source"
  std::uint64_t sequence_number = 0;
  std::int64_t t_ns = 0;
};

struct StreamGap {
  std::string stream;
  std::uint64_t after_sequence = 0, missing = 0;
  std::int64_t t_ns = 0;  // stamp of the sample after the gap
};

// Missing sequence numbers within each stream (samples in any order).
std::vector<StreamGap> sequence_gaps(std::vector<StreamSample> samples);

struct DrillObservations {
  std::int64_t fault_ns = 0;
  std::int64_t recovery_ns = -1;  // when the operator's reset was sent
  std::int64_t engage_ns = -1;    // when the operator's engage was sent (-1: none)
  std::int64_t end_ns = 0;        // end of the observation
  bool fault_recorded = false;    // the fault/injection sample is in the recording
  std::vector<StatusSample> status;
  std::vector<MotionSample> motion;
  std::vector<SpatSample> spat;  // the actual light's signal group the drill watches
  std::vector<StreamGap> gaps;
  int collisions = -1;  // from the twin's summary; -1: no summary
  std::uint64_t rejected_packets = 0;
};

struct DrillVerdict {
  bool passed = false;
  std::vector<std::string> failures;  // each names the figure and its bound
  double speed_at_fault_mps = 0.0;
  double detection_s = -1.0;  // fault -> response; -1: none
  std::string state_reached, reason;
  double peak_decel_mps2 = 0.0, peak_jerk_mps3 = 0.0;
  double standstill_s = -1.0;         // fault -> standstill
  double standstill_offset_m = -1.0;  // from the lane's centre, at standstill
  double recovery_s = -1.0;           // reset -> ENGAGED (READY without an engage)
};

DrillVerdict judge_drill(const DrillExpectation& expected, const DrillObservations& seen);

// Peak deceleration and jerk while moving, after t0_ns. Jerk is taken over
// spans of at least 0.1 s, so that it measures the ride and not the
// numerical noise of differencing 100 Hz samples.
double peak_decel_mps2(const std::vector<MotionSample>& motion, std::int64_t t0_ns);
double peak_jerk_mps3(const std::vector<MotionSample>& motion, std::int64_t t0_ns);

}  // namespace vil::front
