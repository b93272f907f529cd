#include "actuator_config.hpp"

#include <cmath>

#include "vil/core/clock.hpp"

namespace vil::actuator_node {

namespace {

// The window in seconds, the counts in checks (one per loop step).
safety::E2eLimits read_e2e_limits(vil::config::ConfigReader& r, double loop_rate_hz) {
  safety::E2eLimits e;
  const double window_s = r.number("window_s", 0.01, 60.0);
  e.window = static_cast<int>(std::lround(window_s * loop_rate_hz));
  const auto count = [&](const char* key) { return static_cast<int>(r.integer(key, 0, safety::kE2eMaxWindow)); };
  e.min_ok_init = count("min_ok_init");
  e.max_error_init = count("max_error_init");
  e.min_ok_valid = count("min_ok_valid");
  e.max_error_valid = count("max_error_valid");
  e.min_ok_invalid = count("min_ok_invalid");
  e.max_error_invalid = count("max_error_invalid");
  if (const auto error = safety::e2e_limits_error(e)) {
    r.refuse("window_s", "at loop_rate_hz " + std::to_string(loop_rate_hz) + ": " + *error);
  }
  return e;
}

void read_can_e2e(vil::config::ConfigReader r, double loop_rate_hz, safety::SafetyLimits& limits) {
  limits.can_e2e = read_e2e_limits(r, loop_rate_hz);
  limits.can_max_delta_counter = static_cast<int>(r.integer("max_delta_counter", 1, 15));
}

void read_command_e2e(vil::config::ConfigReader r, double loop_rate_hz, safety::SafetyLimits& limits) {
  limits.command_e2e = read_e2e_limits(r, loop_rate_hz);
  limits.command_max_delta_sequence = static_cast<std::uint64_t>(r.integer("max_delta_sequence", 1, 1000));
}

safety::SafetyLimits read_limits(vil::config::ConfigReader r, double loop_rate_hz) {
  safety::SafetyLimits l{};
  l.command_timeout_ns = vil::core::s_to_ns(r.number("command_timeout_s", 0.01, 5.0));
  l.stale_stamp_ns = vil::core::s_to_ns(r.number("stale_stamp_s", 0.01, 5.0));
  l.future_stamp_ns = vil::core::s_to_ns(r.number("future_stamp_s", 0.0, 5.0));
  l.heartbeat_timeout_ns = vil::core::s_to_ns(r.number("heartbeat_timeout_s", 0.1, 30.0));
  l.can_rx_timeout_cycles = static_cast<int>(r.integer("can_rx_timeout_cycles", 1, 100));
  read_can_e2e(r.section("can_e2e"), loop_rate_hz, l);
  read_command_e2e(r.section("command_e2e"), loop_rate_hz, l);
  l.accel_min_mps2 = r.number("accel_min_mps2", -15.0, 0.0);
  l.accel_max_mps2 = r.number("accel_max_mps2", 0.0, 10.0);
  l.curvature_abs_max_1pm = r.number("curvature_abs_max_1pm", 0.0, 1.0);
  l.standstill_speed_mps = r.number("standstill_speed_mps", 0.01, 1.0);
  l.speed_disagreement_mps = r.number("speed_disagreement_mps", 0.1, 10.0);
  l.speed_disagreement_ratio = r.number("speed_disagreement_ratio", 0.01, 1.0);
  l.speed_disagreement_window_ns = vil::core::s_to_ns(r.number("speed_disagreement_window_s", 0.01, 5.0));
  return l;
}

safety::StopProfileLimits read_stop(vil::config::ConfigReader r) {
  safety::StopProfileLimits s{};
  s.decel_mps2 = r.number("decel_mps2", 0.5, 8.0);
  s.jerk_mps3 = r.number("jerk_mps3", 0.5, 20.0);
  s.hold_decel_mps2 = r.number("hold_decel_mps2", 0.1, 8.0);
  s.off_centre_m = r.number("off_centre_m", 0.0, 2.0);
  s.off_centre_decel_mps2 = r.number("off_centre_decel_mps2", 0.5, s.decel_mps2);
  return s;
}

safety::LaneHoldLimits read_lane_hold(vil::config::ConfigReader r, const safety::SafetyLimits& limits) {
  safety::LaneHoldLimits h{};
  h.correction_time_s = r.number("correction_time_s", 0.1, 5.0);
  h.correction_min_length_m = r.number("correction_min_length_m", 0.1, 20.0);
  h.lateral_accel_max_mps2 = r.number("lateral_accel_max_mps2", 0.5, 8.0);
  h.curvature_abs_max_1pm = limits.curvature_abs_max_1pm;
  h.standstill_speed_mps = limits.standstill_speed_mps;
  return h;
}

}  // namespace

ActuatorConfig read_actuator_config(vil::config::ConfigReader& r) {
  ActuatorConfig c;
  c.loop_rate_hz = r.number("loop_rate_hz", 10.0, 2000.0);
  c.actuation_offset_s = r.number("actuation_offset_s", 0.0, 0.9 / c.loop_rate_hz);
  c.late_frame_retry_s = r.number("late_frame_retry_s", 0.0, c.actuation_offset_s);
  c.can_bus = r.text("can_bus");
  c.auto_engage = r.flag("auto_engage");
  c.limits = read_limits(r.section("limits"), c.loop_rate_hz);
  c.stop = read_stop(r.section("stop"));
  c.lane_hold = read_lane_hold(r.section("lane_hold"), c.limits);
  c.longitudinal.drive_engage_nm = r.section("longitudinal").number("drive_engage_nm", 0.0, 500.0);
  return c;
}

}  // namespace vil::actuator_node
