# Short corridor for fast tests: about 1 km, two lanes, two signals.
name: short
route_length_m: 1000
lane_count: 2
lane_width_m: 3.5
speed_limit_mps: 13.9
ego:
  start_s_m: 0
  lane: 0
  speed_mps: 10
traffic:
  vehicles_per_lane: 4
  speed_min_mps: 7
  speed_max_mps: 13
signals:
  - {id: "I1", signal_group: 2, stop_line_s_m: 420, green_s: 27, yellow_s: 3, red_s: 30, offset_s: 0}
  - {id: "I2", signal_group: 2, stop_line_s_m: 860, green_s: 32, yellow_s: 3, red_s: 35, offset_s: 17}
