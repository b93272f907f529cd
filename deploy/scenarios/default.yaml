# The default scenario: a 4 km two-lane one-way urban corridor with eight
# signalized intersections (deploy/scenarios/corridor_4km, built by
# netconvert). Traffic settles for warmup_s before the ego enters at s = 0.
name: default
network: corridor_4km
demand: demand.rou.xml
additional: [busstops.add.xml]
sumo_step_s: 0.1
warmup_s: 600
route_length_m: 4000
ego: {route: ego_route, type: ego, start_s_m: 20, lane: 0, speed_mps: 10}
intersections:
  - {id: I1, tls: J1, actual: false}
  - {id: I2, tls: J2, actual: false}
  - {id: I3, tls: J3, actual: false}
  - {id: I4, tls: J4, actual: false}
  - {id: I5, tls: J5, actual: false}
  - {id: I6, tls: J6, actual: false}
  - {id: I7, tls: J7, actual: false}
  - {id: I8, tls: J8, actual: false}
