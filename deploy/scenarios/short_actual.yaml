# The short scenario with its first light "actual": SUMO's J1 follows the roadside
# unit (vil-rsu -> vil-spat-ingest -> spat/actual) in real-time mode.
# About 1 km, two lanes, two signalized intersections (deploy/scenarios/corridor_1km).
name: short_actual
network: corridor_1km
demand: demand.rou.xml
additional: [busstops.add.xml]
sumo_step_s: 0.1
warmup_s: 120
route_length_m: 1000
ego: {route: ego_route, type: ego, start_s_m: 20, lane: 0, speed_mps: 10}
intersections:
  - {id: I1, tls: J1, actual: true}
  - {id: I2, tls: J2, actual: false}
