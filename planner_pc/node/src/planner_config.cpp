#include "planner_config.hpp"

namespace vil::planner_node {

PlannerConfig read_planner_config(vil::config::ConfigReader& r) {
  PlannerConfig c;
  c.planner_rate_hz = r.number("planner_rate_hz", 0.1, 20.0);
  c.control_rate_hz = r.number("control_rate_hz", 1.0, 200.0);
  c.mpc_on_vehicle_state = r.choice("mpc_trigger", {"vehicle_state", "clock"}) == "vehicle_state";
  const std::string strategy = r.choice("strategy", vp::strategy_name_set());
  c.core.strategy = vp::parse_strategy(strategy).value_or(vp::Strategy::kProposed);
  c.core.road.lane_count = static_cast<int>(r.integer("lane_count", 1, 6));
  c.core.road.lane_width_m = r.number("lane_width_m", 2.5, 5.0);
  c.core.road.speed_limit_mps = r.number("speed_limit_mps", 1.0, 40.0);
  c.core.energy.c1 = r.number("energy_c1", 0.0, 100.0);
  c.core.energy.c2 = r.number("energy_c2", 0.0, 1e5);
  c.core.lk_weights.energy_per_kj = r.number("weight_energy_per_kj", 0.0, 1e3);
  c.core.lk_weights.smooth = r.number("weight_smooth", 0.0, 1e4);
  c.core.lk_weights.track = r.number("weight_track", 0.0, 1e4);
  c.core.t_gap_s = r.number("t_gap_s", 0.0, 5.0);
  c.core.d_safe_m = r.number("d_safe_m", 0.0, 50.0);
  c.core.queue_restart_gap_m = r.number("queue_restart_gap_m", 0.0, 50.0);
  c.core.timed_approach = r.flag("timed_approach");
  c.core.timed.min_arrival_speed_mps = r.number("timed_approach_min_arrival_mps", 0.0, 30.0);
  c.core.timed.decel_mps2 = r.number("timed_approach_decel_mps2", 0.1, 5.0);
  c.core.timed.start_wave_s_per_m = r.number("queue_start_wave_s_per_m", 0.0, 1.0);
  c.core.timed.restart_margin_s = r.number("queue_restart_margin_s", 0.0, 10.0);
  c.core.lc_d_min_m = r.number("lane_change_d_min_m", 0.0, 10.0);
  c.core.lane_change_min_speed_mps = r.number("lane_change_min_speed_mps", 0.0, 30.0);
  c.core.gap_approach_lookahead_s = r.number("lane_change_gap_lookahead_s", 0.0, 60.0);
  c.core.lane_change_heading_max_rad = r.number("lane_change_heading_max_rad", 0.05, 1.6);
  c.core.lane_change_rear_gap.reaction_s = r.number("lane_change_rear_reaction_s", 0.0, 5.0);
  c.core.lane_change_rear_gap.decel_mps2 = r.number("lane_change_rear_decel_mps2", 0.5, 10.0);
  c.core.lane_change_rear_gap.time_gap_s = r.number("lane_change_rear_time_gap_s", 0.0, 5.0);
  c.core.lane_change_commit_lookahead_s = r.number("lane_change_commit_lookahead_s", 0.0, 5.0);
  c.core.lane_change_confirm_plans = static_cast<int>(r.integer("lane_change_confirm_plans", 1, 10));
  c.core.abandon_called_off_lane_change = r.flag("abandon_called_off_lane_change");
  c.core.lc_vehicles_per_lane_side = static_cast<int>(r.integer("lane_change_obstacles_per_lane_side", 0, 20));
  c.core.selector.left_turner_blocks = r.flag("left_turner_rule");
  c.core.selector.blocked_queue_rule = r.flag("blocked_queue_rule");
  c.core.selector.lane_change_margin_s = r.number("lane_change_margin_s", 0.0, 30.0);
  c.core.selector.keep_right = r.flag("keep_right");
  c.core.selector.next_green_window = r.flag("next_green_window");
  c.core.lane_planner.lights = static_cast<int>(r.integer("lane_planner_lights", 1, 6));
  c.core.lane_planner.time_weight_j_per_s = r.number("lane_planner_time_weight_j_per_s", 0.0, 1e6);
  c.core.lane_planner.lane_change_cost_j = r.number("lane_planner_lane_change_cost_j", 0.0, 1e7);
  c.core.lane_planner.engine_restart_j = r.number("lane_planner_engine_restart_j", 0.0, 1e7);
  c.core.lane_planner.keep_right_cost_j = r.number("lane_planner_keep_right_cost_j", 0.0, 1e7);
  c.core.lane_planner.left_turners_block = r.flag("lane_planner_left_turners_block");
  c.core.lane_planner.times_arrival = r.flag("lane_planner_times_arrival");
  c.mpc.dt_s = 1.0 / c.control_rate_hz;
  c.mpc.accel_min_mps2 = r.number("accel_min_mps2", -10.0, 0.0);
  c.mpc.accel_max_mps2 = r.number("accel_max_mps2", 0.0, 5.0);
  return c;
}

}  // namespace vil::planner_node
