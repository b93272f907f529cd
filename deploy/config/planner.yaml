# vil-planner configuration. Every key is required.
runtime:
  qos_file: qos/vil_qos.xml  # QoS profiles of every topic and the transports (relative to deploy/)
  heartbeat_rate_hz: 1  # health/heartbeat, with the process's state and counters
  # Real time: sent this far into its period, off the control loops' instants (docs/deployment.md).
  heartbeat_phase_s: 0.0075
  lockstep_timeout_s: 10  # lockstep: a tick's samples or acks missing this long end the run (exit 3)
  discovery_timeout_s: 20  # start-up: peers not matched within this end the run (exit 4)
  transport: default        # default (shared memory and UDPv4) | shm | udp; --transport overrides it
  period_grid_s: 0           # real time: > 0 starts every period on a multiple of this on the steady clock; 0: from the start
planner:
  planner_rate_hz: 1        # paper: trajectory planner at 1 Hz
  control_rate_hz: 20       # tracking MPC
  mpc_trigger: vehicle_state  # real time: MPC on vehicle/state arrival (at most control_rate_hz) | clock
  strategy: proposed        # proposed | baseline | selector_only | energy_only | energy_only_timed | lane_planner | lane_planner_lanes | lane_planner_speed (planner_pc/README.md)
  t_gap_s: 1.5              # front-vehicle time gap
  d_safe_m: 10              # paper
  queue_restart_gap_m: 5    # standing behind a standing car: move up once the gap is this much over d_safe
  timed_approach: false     # energy-aware strategies time their arrival at a red line or a standing queue (docs/measurements.md, "Timed approach")
  road:                     # road geometry of the corridor
    lane_count: 2  # lanes of the corridor, counted from the right
    lane_width_m: 3.5  # lane width
    speed_limit_mps: 13.9  # speed limit (v_max of the OCPs)
  curves:                   # the route's curves (map/route): the OCPs' v_max is lowered ahead of them
    lateral_accel_max_mps2: 2.5  # v^2 |kappa| in a curve (urban comfort)
    approach_decel_mps2: 1.0     # slowing for a curve ahead at most this hard
    preview_m: 150               # curves this far ahead are seen
  energy:                   # paper eq. 2/3, identified values (vil-energy-fit)
    c1: 4.47  # energy model eq. 2: c1 T v (wheel power), identified by vil-energy-fit
    c2: 1522.23  # energy model eq. 2: c2 v (power that rises with speed)
  lane_keeping:             # lane-keeping cost weights (the energy term is off in the baseline)
    energy_per_kj: 3.0  # weight of the energy term (the paper's stage cost)
    smooth: 10  # weight of the input rates
    track: 1  # weight of tracking the reference speed
  timed:                    # the timed approach (timed_approach)
    min_arrival_speed_mps: 3  # only where the ego arrives rolling at least this fast
    decel_mps2: 0.67        # slowing at this rate to the crawl that arrives in time: c2 / (c1 m r_eff)
    start_wave_s_per_m: 0.09  # a queued car starts this long after the green per metre from the line (docs/measurements.md, "Timed approach")
    restart_margin_s: 2     # and its slot is clear to roll into this much later
  selector:                 # the lane selector (Sec. III) and its rules
    left_turner_blocks: false  # shared-lane rule (docs/measurements.md, "Shared through/left lane"): a lane behind a left indicator is NONPASS
    blocked_queue_rule: false  # a queue head standing at the line in an old green blocks its lane
    lane_change_margin_s: 2    # another passing lane must arrive this much earlier (0: paper)
    keep_right: true           # passing lanes arriving equally soon: the rightmost (true) or the current one (false)
    next_green_window: false   # in RED, a lane passes only if the ego arrives before the next green ends (SPaT's next phases; false: paper)
  lane_change:              # the lane-change OCP (OBCA) and when a lane change starts
    d_min_m: 1.0            # OBCA safety distance
    min_speed_mps: 5.0      # no new lane change in a crawling queue, nor one whose plan crawls between the lanes
    gap_approach_lookahead_s: 15  # no gap within the LC horizon: slow or speed up to one reachable this soon (0: give up, paper)
    heading_max_rad: 0.25   # OCP heading bound (paper: pi/2)
    rear_gap:               # no LC starts that the car behind in the target lane follows only by braking harder than UN R157 allows (5.2.6.5)
      reaction_s: 0.4       # its reaction time
      decel_mps2: 3.0       # its deceleration after it
      time_gap_s: 1.0       # the seconds of the ego's travel it keeps
    commit_lookahead_s: 1.0  # a failed LC re-plan: the last plan is followed if the ego is over the line this soon
    confirm_plans: 1        # consecutive plans asking for a target before a lane change starts (1: paper)
    abandon_called_off: true  # a change the selector calls off near the lane centre (0.5 m) is abandoned
    vehicles_per_lane_side: 0  # the OCP avoids the N nearest ahead and behind per lane; 0: all within 80 m
  lane_planner:             # the lane planner (strategy lane_planner; docs/measurements.md, "The lane planner")
    lights: 3               # lights ahead searched
    time_weight_j_per_s: 4000  # a second of travel time costs this much energy
    lane_change_cost_j: 60000  # and a lane change this much
    engine_restart_j: 42600    # each engine start: the twin's 1 g of fuel
    keep_right_cost_j: 30000   # each light passed left of the rightmost lane (keep right)
    times_arrival: true        # the timed approach aims at its arrival at the next line too
    left_turners_block: true   # a lane with a left indicator ahead does not discharge in the through green
  mpc:                      # tracking MPC input bounds
    accel_min_mps2: -4.0  # least acceleration the MPC commands
    accel_max_mps2: 2.0  # greatest acceleration the MPC commands
