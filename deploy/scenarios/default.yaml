# Default corridor: 4 km, two lanes, eight fixed-time signals with varied
# cycles and offsets so that no single speed catches every green.
name: default
route_length_m: 4000
lane_count: 2
lane_width_m: 3.5
speed_limit_mps: 13.9
ego:
  start_s_m: 0
  lane: 0
  speed_mps: 10
traffic:
  vehicles_per_lane: 12
  speed_min_mps: 6
  speed_max_mps: 13
signals:
  - {id: "I1", signal_group: 2, stop_line_s_m: 380, green_s: 27, yellow_s: 3, red_s: 30, offset_s: 0}
  - {id: "I2", signal_group: 2, stop_line_s_m: 820, green_s: 32, yellow_s: 3, red_s: 35, offset_s: 17}
  - {id: "I3", signal_group: 2, stop_line_s_m: 1290, green_s: 25, yellow_s: 3, red_s: 42, offset_s: 41}
  - {id: "I4", signal_group: 2, stop_line_s_m: 1710, green_s: 35, yellow_s: 4, red_s: 31, offset_s: 8}
  - {id: "I5", signal_group: 2, stop_line_s_m: 2240, green_s: 30, yellow_s: 3, red_s: 47, offset_s: 55}
  - {id: "I6", signal_group: 2, stop_line_s_m: 2760, green_s: 28, yellow_s: 3, red_s: 29, offset_s: 23}
  - {id: "I7", signal_group: 2, stop_line_s_m: 3270, green_s: 33, yellow_s: 4, red_s: 38, offset_s: 62}
  - {id: "I8", signal_group: 2, stop_line_s_m: 3780, green_s: 26, yellow_s: 3, red_s: 36, offset_s: 12}
