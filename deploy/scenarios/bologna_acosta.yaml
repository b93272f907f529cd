# Bologna, Via Andrea Costa: a real signalized arterial (../shared/maps/
# bologna_acosta, SOURCES.md there: the iTETRIS scenario of DLR-TS/
# sumo-scenarios, real traffic-light programmes, demand from measured
# counts, bus lanes, curved roads with one to three lanes). The files are
# read where they are, beside this repository, not copied into it. The ego
# drives the street's own route, about 1.24 km through the light 219.
name: bologna_acosta
network: ../../../shared/maps/bologna_acosta/acosta_buslanes.net.xml
demand: ../../../shared/maps/bologna_acosta/acosta.rou.xml
additional:
  - ego_vtype.add.xml
  - ../../../shared/maps/bologna_acosta/acosta_vtypes.add.xml
  - ../../../shared/maps/bologna_acosta/acosta_bus_stops.add.xml
  - ../../../shared/maps/bologna_acosta/acosta_busses.rou.xml
  - ../../../shared/maps/bologna_acosta/acosta_tls.add.xml
sumo_step_s: 0.1
warmup_s: 300
route_length_m: 1200
ego:
  edges: ["78[0]", 56a, 56b, 77bc, 77cd, 53cd, "53[0]", "53[1][0]", "79", "68", "11", "84", "180", "136"]
  type: ego
  start_s_m: 20
  lane: 0
  speed_mps: 10
intersections:
  - {id: I219, tls: "219", actual: false}
