#include "planner_config.hpp"

#include "planner_snapshot.hpp"

namespace vil::planner_node {

namespace {

void read_selector(vil::config::ConfigReader r, vp::LaneSelectorParams& s) {
  s.left_turner_blocks = r.flag("left_turner_blocks");
  s.blocked_queue_rule = r.flag("blocked_queue_rule");
  s.lane_change_margin_s = r.number("lane_change_margin_s", 0.0, 30.0);
  s.keep_right = r.flag("keep_right");
  s.next_green_window = r.flag("next_green_window");
}

void read_timed(vil::config::ConfigReader r, vp::TimedApproachParams& t) {
  t.min_arrival_speed_mps = r.number("min_arrival_speed_mps", 0.0, 30.0);
  t.decel_mps2 = r.number("decel_mps2", 0.1, 5.0);
  t.start_wave_s_per_m = r.number("start_wave_s_per_m", 0.0, 1.0);
  t.restart_margin_s = r.number("restart_margin_s", 0.0, 10.0);
}

void read_lane_change(vil::config::ConfigReader r, vp::LaneChangeParams& lc) {
  lc.d_min_m = r.number("d_min_m", 0.0, 10.0);
  lc.min_speed_mps = r.number("min_speed_mps", 0.0, 30.0);
  lc.gap_approach_lookahead_s = r.number("gap_approach_lookahead_s", 0.0, 60.0);
  lc.heading_max_rad = r.number("heading_max_rad", 0.05, 1.6);
  auto rear = r.section("rear_gap");
  lc.rear_gap.reaction_s = rear.number("reaction_s", 0.0, 5.0);
  lc.rear_gap.decel_mps2 = rear.number("decel_mps2", 0.5, 10.0);
  lc.rear_gap.time_gap_s = rear.number("time_gap_s", 0.0, 5.0);
  lc.commit_lookahead_s = r.number("commit_lookahead_s", 0.0, 5.0);
  lc.confirm_plans = static_cast<int>(r.integer("confirm_plans", 1, 10));
  lc.abandon_called_off = r.flag("abandon_called_off");
  lc.vehicles_per_lane_side = static_cast<int>(r.integer("vehicles_per_lane_side", 0, 20));
}

void read_lane_planner(vil::config::ConfigReader r, vp::LanePlannerParams& lp) {
  lp.lights = static_cast<int>(r.integer("lights", 1, 6));
  lp.time_weight_j_per_s = r.number("time_weight_j_per_s", 0.0, 1e6);
  lp.lane_change_cost_j = r.number("lane_change_cost_j", 0.0, 1e7);
  lp.engine_restart_j = r.number("engine_restart_j", 0.0, 1e7);
  lp.keep_right_cost_j = r.number("keep_right_cost_j", 0.0, 1e7);
  lp.times_arrival = r.flag("times_arrival");
  lp.left_turners_block = r.flag("left_turners_block");
}

}  // namespace

PlannerConfig read_planner_config(vil::config::ConfigReader& r) {
  PlannerConfig c;
  c.planner_rate_hz = r.number("planner_rate_hz", 0.1, 20.0);
  c.control_rate_hz = r.number("control_rate_hz", 1.0, 200.0);
  c.mpc_on_vehicle_state = r.choice("mpc_trigger", {"vehicle_state", "clock"}) == "vehicle_state";
  const std::string strategy = r.choice("strategy", vp::strategy_name_set());
  c.core.strategy = vp::parse_strategy(strategy).value_or(vp::Strategy::kProposed);
  c.core.t_gap_s = r.number("t_gap_s", 0.0, 5.0);
  c.core.d_safe_m = r.number("d_safe_m", 0.0, 50.0);
  c.core.queue_restart_gap_m = r.number("queue_restart_gap_m", 0.0, 50.0);
  c.core.timed_approach = r.flag("timed_approach");
  read_road(r.section("road"), c.core.road);
  auto curves = r.section("curves");
  c.curves.lateral_accel_max_mps2 = curves.number("lateral_accel_max_mps2", 0.5, 10.0);
  c.curves.approach_decel_mps2 = curves.number("approach_decel_mps2", 0.1, 5.0);
  c.curves.preview_m = curves.number("preview_m", 0.0, 1000.0);
  auto energy = r.section("energy");
  c.core.energy.c1 = energy.number("c1", 0.0, 100.0);
  c.core.energy.c2 = energy.number("c2", 0.0, 1e5);
  auto lk = r.section("lane_keeping");
  c.core.lane_keeping.energy_per_kj = lk.number("energy_per_kj", 0.0, 1e3);
  c.core.lane_keeping.smooth = lk.number("smooth", 0.0, 1e4);
  c.core.lane_keeping.track = lk.number("track", 0.0, 1e4);
  read_timed(r.section("timed"), c.core.timed);
  read_selector(r.section("selector"), c.core.selector);
  read_lane_change(r.section("lane_change"), c.core.lane_change);
  read_lane_planner(r.section("lane_planner"), c.core.lane_planner);
  auto mpc = r.section("mpc");
  c.mpc.dt_s = 1.0 / c.control_rate_hz;
  c.mpc.accel_min_mps2 = mpc.number("accel_min_mps2", -10.0, 0.0);
  c.mpc.accel_max_mps2 = mpc.number("accel_max_mps2", 0.0, 5.0);
  return c;
}

}  // namespace vil::planner_node
