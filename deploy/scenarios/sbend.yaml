# A curved, geo-referenced corridor (deploy/scenarios/corridor_sbend, built
# by netconvert from make_corridor.py): an S-bend of two 60 degree arcs of
# 150 m radius before the first light, a third lane added on the left that
# becomes the second light's left-turn pocket, UTM zone 10 in its location.
name: sbend
network: corridor_sbend
demand: demand.rou.xml
additional: [busstops.add.xml]
sumo_step_s: 0.1
warmup_s: 120
route_length_m: 1200
ego: {route: ego_route, type: ego, start_s_m: 20, lane: 0, speed_mps: 10}
intersections:
  - {id: I1, tls: J1, actual: false}
  - {id: I2, tls: J2, actual: false}
