# vil-rsu configuration: the roadside unit stand-in. Paths are relative to deploy/.
rsu:
  signal_plan: scenarios/corridor_4km/signal_plan.yaml  # the plan of the actual lights (make_corridor.py)
  lights: []                  # SUMO ids of the lights to broadcast; [] = every light of the plan
  destination: 127.0.0.1:47960  # where vil-spat-ingest listens
  spat_rate_hz: 10            # J2735 SPaT, as a roadside unit sends it
  map_rate_hz: 1              # MAP
  ieee1609_wrap: false        # true: each MessageFrame inside IEEE 1609.2 unsecuredData
