# A planner snapshot for `vil plan` (or `build/bin/vil-plan`). Every key is
# required but the road (the planner configuration's when absent), a
# signal's green_elapsed_s and next_phases, a vehicle's accel_mps2 (0 when
# absent) and its turn_signal (none | left | right | hazard; none when
# absent). Coordinates are along the route: s in metres from the route start,
# lanes counted from the right (0), lateral offsets from the lane centre.
# `vil dump RECORDING --snapshot-at T` writes one from a recording.
time_s: 120.0
strategy: proposed            # any strategy of config/planner.yaml
road: {lane_count: 2, lane_width_m: 3.5, speed_limit_mps: 13.9}
ego:
  s_m: 1000.0
  speed_mps: 10.0
  e_y_m: 0.0                  # from the centre of the ego's lane
  e_psi_rad: 0.0
  lane_index: 0
  torque_nm: 0.0              # wheel torque being applied now (u_k)
  curvature_1pm: 0.0
vehicles:                     # surrounding vehicles; accel_mps2 feeds the lane change's prediction
  - {lane_index: 0, s_m: 1095.0, lateral_offset_m: 0.0, speed_mps: 0.0, length_m: 4.6, width_m: 1.8}
  - {lane_index: 1, s_m: 960.0, lateral_offset_m: 0.0, speed_mps: 10.0, length_m: 4.6, width_m: 1.8}
signals:                      # SPaT per signal ahead; a GREEN may carry green_elapsed_s, the time since its
                              # onset (the blocked-queue rule: a head standing at the line after lost time + headway);
                              # any may carry next_phases, the colours after the current one
                              # ([{phase: GREEN, duration_s: 27}, ...]; the next_green_window rule)
  - {stop_line_s_m: 1120.0, lanes: [0, 1], phase: RED, remaining_s: 12.0}
