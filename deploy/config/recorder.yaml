# vil-recorder configuration. Every key is required.
runtime:
  qos_file: qos/vil_qos.xml  # QoS profiles of every topic and the transports (relative to deploy/)
  heartbeat_rate_hz: 1  # health/heartbeat, with the process's state and counters
  lockstep_timeout_s: 10  # lockstep: a tick's samples or acks missing this long end the run (exit 3)
  discovery_timeout_s: 20  # start-up: peers not matched within this end the run (exit 4)
recorder: {}
