# vil-recorder configuration. Every key is required.
runtime:
  qos_file: qos/vil_qos.xml  # QoS profiles of every topic and the transports (relative to deploy/)
  heartbeat_rate_hz: 1  # health/heartbeat, with the process's state and counters
  # Real time: sent this far into its period, off the control loops' instants (docs/deployment.md).
  heartbeat_phase_s: 0.0075
  lockstep_timeout_s: 10  # lockstep: a tick's samples or acks missing this long end the run (exit 3)
  discovery_timeout_s: 20  # start-up: peers not matched within this end the run (exit 4)
  transport: default        # default (shared memory and UDPv4) | shm | udp; --transport overrides it
  period_grid_s: 0           # real time: > 0 starts every period on a multiple of this on the steady clock; 0: from the start
recorder: {}
