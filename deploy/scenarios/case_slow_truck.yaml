# The case of issue 7 on the 1 km corridor (deploy/scenarios/corridor_1km):
# no random traffic, one truck held to 6 m/s in the right lane, 40 m ahead
# of the ego, which enters at the first light's green onset. Behind the
# truck the ego reaches the light after the green and must stop; in the free
# left lane it passes. test_experiment asserts exactly that: the baseline
# stops, the proposed strategy changes lane and passes without a full stop.
name: case_slow_truck
network: corridor_1km
demand: slow_truck.rou.xml
additional: []
sumo_step_s: 0.1
warmup_s: 160
route_length_m: 1000
ego: {route: ego_route, type: ego, start_s_m: 150, lane: 0, speed_mps: 10}
intersections:
  - {id: I1, tls: J1, actual: false}
  - {id: I2, tls: J2, actual: false}
