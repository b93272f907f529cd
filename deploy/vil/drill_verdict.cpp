#include "drill_verdict.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

namespace vil::front {
namespace {

constexpr double kStandstillMps = 0.1;
constexpr double kMovingMps = 0.5;
constexpr double kJerkSpanS = 0.1;
constexpr double kSteadySpeedMps = 2.0;  // the drill injects only into a moving vehicle
constexpr double kStandstillMarginS = 1.5;

double seconds(std::int64_t ns) {
  return 1e-9 * static_cast<double>(ns);
}

std::string figure(const char* what, double value, const char* op, double bound, const char* unit) {
  char text[200];
  std::snprintf(text, sizeof text, "%s %.3f %s (bound %s %.3f %s)", what, value, unit, op, bound, unit);
  return text;
}

const StatusSample* status_at(const std::vector<StatusSample>& status, std::int64_t t_ns) {
  const StatusSample* at = nullptr;
  for (const auto& s : status) {
    if (s.t_ns > t_ns) break;
    at = &s;
  }
  return at;
}

const StatusSample* first_status(const std::vector<StatusSample>& status, std::int64_t after_ns,
                                 const std::string& state) {
  for (const auto& s : status) {
    if (s.t_ns >= after_ns && s.state == state) return &s;
  }
  return nullptr;
}

double speed_at(const std::vector<MotionSample>& motion, std::int64_t t_ns) {
  double v = 0.0;
  for (const auto& m : motion) {
    if (m.t_ns > t_ns) break;
    v = m.speed_mps;
  }
  return v;
}

void judge_failsafe(const DrillExpectation& e, const DrillObservations& o, DrillVerdict& v) {
  const auto* fs = first_status(o.status, o.fault_ns, "FAILSAFE");
  if (fs == nullptr) {
    v.failures.push_back("the actuator unit never reached FAILSAFE");
    return;
  }
  v.detection_s = seconds(fs->t_ns - o.fault_ns);
  v.state_reached = fs->state;
  v.reason = fs->reason;
  if (v.detection_s > e.detection_bound_s) {
    v.failures.push_back(figure("detection", v.detection_s, "<=", e.detection_bound_s, "s"));
  }
  if (!e.reasons.empty() && std::find(e.reasons.begin(), e.reasons.end(), fs->reason) == e.reasons.end()) {
    v.failures.push_back("FAILSAFE for '" + fs->reason + "', not for the expected reason");
  }
  if (!e.vehicle_observable) return;
  for (const auto& m : o.motion) {
    if (m.t_ns >= fs->t_ns && m.speed_mps < kStandstillMps) {
      v.standstill_s = seconds(m.t_ns - o.fault_ns);
      v.standstill_offset_m = std::fabs(m.lane_offset_m);
      break;
    }
  }
  const double bound_s =
      e.detection_bound_s + v.speed_at_fault_mps / e.decel_mps2 + e.decel_mps2 / e.jerk_mps3 + kStandstillMarginS;
  if (v.standstill_s < 0.0) {
    v.failures.push_back("the vehicle never came to a standstill");
  } else if (v.standstill_s > bound_s) {
    v.failures.push_back(figure("standstill", v.standstill_s, "<=", bound_s, "s"));
  }
  if (e.max_standstill_offset_m >= 0.0 && v.standstill_offset_m > e.max_standstill_offset_m) {
    v.failures.push_back(figure("offset from the lane's centre at standstill", v.standstill_offset_m,
                                "<=", e.max_standstill_offset_m, "m"));
  }
  if (v.peak_decel_mps2 > e.decel_mps2 * e.decel_margin) {
    v.failures.push_back(figure("peak deceleration", v.peak_decel_mps2, "<=", e.decel_mps2 * e.decel_margin, "m/s^2"));
  }
  if (v.peak_jerk_mps3 > e.jerk_mps3 * e.jerk_margin) {
    v.failures.push_back(figure("peak jerk", v.peak_jerk_mps3, "<=", e.jerk_mps3 * e.jerk_margin, "m/s^3"));
  }
}

void judge_stays_engaged(const DrillObservations& o, DrillVerdict& v) {
  for (const auto& s : o.status) {
    if (s.t_ns >= o.fault_ns && s.state != "ENGAGED") {
      v.failures.push_back("the actuator unit left ENGAGED for " + s.state + " (" + s.reason + ") " +
                           std::to_string(seconds(s.t_ns - o.fault_ns)) + " s after the fault");
      return;
    }
  }
  v.state_reached = "ENGAGED";
}

void judge_spat(const DrillExpectation& e, const DrillObservations& o, DrillVerdict& v) {
  const SpatSample* gone = nullptr;
  for (const auto& s : o.spat) {
    if (!s.available && s.t_ns >= o.fault_ns) {
      gone = &s;
      break;
    }
  }
  if (e.spat_stays_available) {
    if (gone != nullptr) v.failures.push_back("the actual light's SPaT went unavailable");
    return;
  }
  if (gone == nullptr) {
    v.failures.push_back("the actual light's SPaT never went unavailable");
    return;
  }
  v.detection_s = seconds(gone->t_ns - o.fault_ns);
  v.state_reached = "SPAT UNAVAILABLE";
  if (v.detection_s > e.detection_bound_s) {
    v.failures.push_back(figure("detection", v.detection_s, "<=", e.detection_bound_s, "s"));
  }
}

void judge_recovery(const DrillExpectation& e, const DrillObservations& o, DrillVerdict& v) {
  if (o.recovery_ns < 0) {
    v.failures.push_back("the recovery action was never taken");
    return;
  }
  const auto* ready = first_status(o.status, o.recovery_ns, "READY");
  const auto* engaged = first_status(o.status, o.recovery_ns, "ENGAGED");
  if (ready == nullptr) v.failures.push_back("not READY after the operator's reset");
  const bool engage_sent = e.operator_engages && o.engage_ns >= 0;
  if (engaged != nullptr && (!engage_sent || engaged->t_ns < o.engage_ns)) {
    v.failures.push_back("ENGAGED " + std::to_string(seconds(engaged->t_ns - o.recovery_ns)) +
                         " s after the reset, without an operator's engage");
    return;
  }
  const StatusSample* back = ready;
  if (e.operator_engages) {
    if (o.engage_ns < 0) {
      v.failures.push_back("the operator's engage was never sent");
      return;
    }
    back = first_status(o.status, o.engage_ns, "ENGAGED");
    if (back == nullptr) {
      v.failures.push_back("not ENGAGED again after the operator's engage");
      return;
    }
  }
  if (back == nullptr) return;
  v.recovery_s = seconds(back->t_ns - o.recovery_ns);
  if (v.recovery_s > e.recovery_bound_s) {
    v.failures.push_back(figure("recovery", v.recovery_s, "<=", e.recovery_bound_s, "s"));
  }
}

void judge_record(const DrillExpectation& e, const DrillObservations& o, DrillVerdict& v) {
  if (!o.fault_recorded) v.failures.push_back("the fault/injection sample is missing from the recording");
  const std::string cut_off = " from " + e.cut_off_source;
  for (const auto& g : o.gaps) {
    const bool of_cut_off = !e.cut_off_source.empty() && g.stream.size() > cut_off.size() &&
                            g.stream.compare(g.stream.size() - cut_off.size(), cut_off.size(), cut_off) == 0;
    if (of_cut_off && g.t_ns >= o.fault_ns) continue;
    v.failures.push_back("recording: " + std::to_string(g.missing) + " sample(s) of " + g.stream + " lost after #" +
                         std::to_string(g.after_sequence) + ", " + std::to_string(seconds(g.t_ns - o.fault_ns)) +
                         " s from the fault");
  }
  if (e.vehicle_observable && o.collisions != 0) {
    v.failures.push_back(o.collisions < 0 ? "no twin summary: collisions unknown"
                                          : std::to_string(o.collisions) + " collision(s) in the twin");
  }
  if (o.rejected_packets < e.min_rejected_packets) {
    v.failures.push_back("only " + std::to_string(o.rejected_packets) + " packets counted as rejected, of " +
                         std::to_string(e.min_rejected_packets) + " malformed");
  }
}

}  // namespace

std::vector<StreamGap> sequence_gaps(std::vector<StreamSample> samples) {
  std::sort(samples.begin(), samples.end(), [](const StreamSample& a, const StreamSample& b) {
    return a.stream != b.stream ? a.stream < b.stream : a.sequence_number < b.sequence_number;
  });
  std::vector<StreamGap> gaps;
  for (std::size_t i = 1; i < samples.size(); ++i) {
    const auto& a = samples[i - 1];
    const auto& b = samples[i];
    if (a.stream == b.stream && b.sequence_number > a.sequence_number + 1) {
      gaps.push_back({b.stream, a.sequence_number, b.sequence_number - a.sequence_number - 1, b.t_ns});
    }
  }
  return gaps;
}

double peak_decel_mps2(const std::vector<MotionSample>& motion, std::int64_t t0_ns) {
  double peak = 0.0;
  for (const auto& m : motion) {
    if (m.t_ns >= t0_ns && m.speed_mps > kMovingMps) peak = std::max(peak, -m.accel_mps2);
  }
  return peak;
}

double peak_jerk_mps3(const std::vector<MotionSample>& motion, std::int64_t t0_ns) {
  double peak = 0.0;
  std::size_t k = 0;
  for (std::size_t i = 0; i < motion.size(); ++i) {
    const auto& a = motion[i];
    if (a.t_ns < t0_ns || a.speed_mps <= kMovingMps) continue;
    k = std::max(k, i + 1);
    while (k < motion.size() && seconds(motion[k].t_ns - a.t_ns) < kJerkSpanS) ++k;
    if (k == motion.size() || motion[k].speed_mps <= kMovingMps) continue;
    const auto& b = motion[k];
    peak = std::max(peak, std::fabs(b.accel_mps2 - a.accel_mps2) / seconds(b.t_ns - a.t_ns));
  }
  return peak;
}

DrillVerdict judge_drill(const DrillExpectation& e, const DrillObservations& o) {
  DrillVerdict v;
  const auto* before = status_at(o.status, o.fault_ns);
  if (before == nullptr || before->state != "ENGAGED") {
    v.failures.push_back("not in steady state at the fault: the actuator unit was " +
                         (before == nullptr ? std::string("silent") : before->state));
  }
  if (e.vehicle_observable) {
    v.speed_at_fault_mps = speed_at(o.motion, o.fault_ns);
    if (v.speed_at_fault_mps < kSteadySpeedMps) {
      v.failures.push_back(figure("speed at the fault", v.speed_at_fault_mps, ">=", kSteadySpeedMps, "m/s"));
    }
    v.peak_decel_mps2 = peak_decel_mps2(o.motion, o.fault_ns);
    v.peak_jerk_mps3 = peak_jerk_mps3(o.motion, o.fault_ns);
  }
  switch (e.response) {
    case DrillResponse::kFailsafe: judge_failsafe(e, o, v); break;
    case DrillResponse::kStaysEngaged: judge_stays_engaged(o, v); break;
    case DrillResponse::kSpatUnavailable:
      judge_stays_engaged(o, v);
      judge_spat(e, o, v);
      break;
  }
  if (e.spat_stays_available && e.response != DrillResponse::kSpatUnavailable) judge_spat(e, o, v);
  if (e.recovery) judge_recovery(e, o, v);
  judge_record(e, o, v);
  v.passed = v.failures.empty();
  return v;
}

}  // namespace vil::front
