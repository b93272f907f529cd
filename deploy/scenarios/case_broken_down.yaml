# A car broken down in the right lane of the 1 km corridor
# (deploy/scenarios/corridor_1km), 100 m before the first light, no other
# traffic: the ego, entering 170 m behind it in that lane, must change to
# the left lane to pass it. The drill planner_kill_in_lane_change kills the
# planner halfway through that lane change.
name: case_broken_down
network: corridor_1km
demand: broken_down.rou.xml
additional: []
sumo_step_s: 0.1
warmup_s: 160
route_length_m: 1000
ego: {route: ego_route, type: ego, start_s_m: 150, lane: 0, speed_mps: 10}
intersections:
  - {id: I1, tls: J1, actual: false}
  - {id: I2, tls: J2, actual: false}
