# Short scenario for fast tests: about 1 km, two lanes, two signalized
# intersections (deploy/scenarios/corridor_1km, built by netconvert).
name: short
network: corridor_1km
demand: demand.rou.xml
additional: [busstops.add.xml]
sumo_step_s: 0.1
warmup_s: 120
route_length_m: 1000
ego: {route: ego_route, type: ego, start_s_m: 20, lane: 0, speed_mps: 10}
intersections:
  - {id: I1, tls: J1, actual: false}
  - {id: I2, tls: J2, actual: false}
