# vil-planner configuration. Every key is required.
runtime:
  qos_file: qos/vil_qos.xml
  heartbeat_rate_hz: 1
  # Real time: sent this far into its period, off the control loops' instants (docs/deployment.md).
  heartbeat_phase_s: 0.0075
  lockstep_timeout_s: 10
  discovery_timeout_s: 20
planner:
  planner_rate_hz: 1        # paper: trajectory planner at 1 Hz
  control_rate_hz: 20       # tracking MPC
  mpc_trigger: vehicle_state  # real time: MPC on vehicle/state arrival (at most control_rate_hz) | clock
  strategy: proposed        # proposed | baseline | selector_only | energy_only | energy_only_timed | lane_planner | lane_planner_lanes | lane_planner_speed (README)
  lane_count: 2             # road geometry of the corridor
  lane_width_m: 3.5
  speed_limit_mps: 13.9
  energy_c1: 4.47           # paper eq. 2/3 identified values (vil-energy-fit)
  energy_c2: 1522.23
  weight_energy_per_kj: 3.0 # lane-keeping cost weights (energy term off in baseline)
  weight_smooth: 10
  weight_track: 1
  t_gap_s: 1.5              # front-vehicle time gap
  d_safe_m: 10              # paper
  queue_restart_gap_m: 5    # standing behind a standing car: move up once the gap is this much over d_safe
  timed_approach: false     # energy-aware strategies time their arrival at a red line or a standing queue (README; docs/measurements.md, "Timed approach")
  timed_approach_min_arrival_mps: 3  # ... only where they arrive rolling at least this fast
  timed_approach_decel_mps2: 0.67    # ... slowing at this rate to the crawl that arrives in time: c2 / (c1 m r_eff)
  queue_start_wave_s_per_m: 0.09     # a queued car starts this long after the green per metre from the line (docs/measurements.md, "Timed approach")
  queue_restart_margin_s: 2          # ... and its slot is clear to roll into this much later
  lane_change_d_min_m: 1.0  # OBCA safety distance
  lane_change_min_speed_mps: 5.0  # no new lane change in a crawling queue, nor one whose plan crawls between the lanes
  lane_change_gap_lookahead_s: 15  # no gap within the LC horizon: slow or speed up to one reachable this soon (0: give up, paper)
  lane_change_heading_max_rad: 0.25  # LC OCP heading bound (paper: pi/2)
  lane_change_rear_reaction_s: 0.4   # no LC starts that the car behind in the target lane follows only by
  lane_change_rear_decel_mps2: 3.0   # ... braking harder than this after this reaction, to keep
  lane_change_rear_time_gap_s: 1.0   # ... this many seconds of the ego's travel (UN R157, 5.2.6.5)
  lane_change_commit_lookahead_s: 1.0  # a failed LC re-plan: the last plan is followed if the ego is over the line this soon
  lane_change_confirm_plans: 1  # consecutive plans asking for a target before a lane change starts (1: paper; README)
  abandon_called_off_lane_change: true  # a change the selector calls off near the lane centre (0.5 m) is abandoned
  lane_change_obstacles_per_lane_side: 0  # LC avoids the N nearest ahead/behind per lane; 0: all within 80 m
  left_turner_rule: false   # shared-lane rules (docs/measurements.md, "Shared through/left lane"): a lane behind a left indicator is NONPASS
  blocked_queue_rule: false # a queue head standing at the line in an old green blocks its lane
  lane_change_margin_s: 2   # another passing lane must arrive this much earlier (0: paper)
  keep_right: true          # passing lanes arriving equally soon: the rightmost (true) or the current one (false)
  next_green_window: false  # in RED, a lane passes only if the ego arrives before the next green ends (SPaT's next phases; false: paper)
  lane_planner_lights: 3    # lane planner: lights ahead searched
  lane_planner_time_weight_j_per_s: 4000  # ... a second of travel time costs this much energy
  lane_planner_lane_change_cost_j: 60000  # ... and a lane change this much (docs/measurements.md, "The lane planner")
  lane_planner_engine_restart_j: 42600    # ... each engine start: the twin's 1 g of fuel
  lane_planner_keep_right_cost_j: 30000   # ... each light passed left of the rightmost lane (keep right)
  lane_planner_times_arrival: true        # ... the timed approach aims at its arrival at the next line too
  lane_planner_left_turners_block: true   # ... a lane with a left indicator ahead does not discharge in the through green
  accel_min_mps2: -4.0      # tracking MPC input bounds
  accel_max_mps2: 2.0
