# The slow-truck case (case_slow_truck.yaml) with the left lane taken: two
# cars at 12 m/s, 12 m apart, the second beside the ego as it enters. No gap
# beside the ego is long enough for it; it changes lane by dropping back
# behind the second car, then passes the truck and the first light.
# test_experiment asserts that the proposed strategy's lane change completes.
name: case_gap_behind
network: corridor_1km
demand: gap_behind.rou.xml
additional: []
sumo_step_s: 0.1
warmup_s: 160
route_length_m: 1000
ego: {route: ego_route, type: ego, start_s_m: 150, lane: 0, speed_mps: 10}
intersections:
  - {id: I1, tls: J1, actual: false}
  - {id: I2, tls: J2, actual: false}
