# vil-spat-ingest configuration (the DSRC adapter). Every key is required.
runtime:
  qos_file: qos/vil_qos.xml  # QoS profiles of every topic and the transports (relative to deploy/)
  heartbeat_rate_hz: 1  # health/heartbeat, with the process's state and counters
  # Real time: sent this far into its period, off the control loops' instants (docs/deployment.md).
  heartbeat_phase_s: 0.0075
  lockstep_timeout_s: 10  # lockstep: a tick's samples or acks missing this long end the run (exit 3)
  discovery_timeout_s: 20  # start-up: peers not matched within this end the run (exit 4)
  transport: default        # default (shared memory and UDPv4) | shm | udp; --transport overrides it
  period_grid_s: 0           # real time: > 0 starts every period on a multiple of this on the steady clock; 0: from the start
spat_ingest:
  listen: 127.0.0.1:47960     # UDP host:port the roadside unit sends to
  poll_rate_hz: 100           # how often the socket is read; spat/actual is published per accepted SPaT
  max_remaining_s: 300        # an end time further ahead is implausible: the packet is dropped
  max_clock_offset_s: 2       # message moy/timeStamp against this host's UTC: stale or future beyond this
  max_overdue_s: 0.5          # an end time this far in the past is implausible
  # The J2735 intersections this adapter follows: id in the scenario, and
  # the MAP laneID of route lane 0, 1, ... (lanes map to signal groups from MAP).
  intersections:
    - {j2735_id: 1, id: I1, lane_ids: [1, 2]}
    - {j2735_id: 2, id: I2, lane_ids: [1, 2]}
    - {j2735_id: 3, id: I3, lane_ids: [1, 2]}
    - {j2735_id: 4, id: I4, lane_ids: [1, 2]}
    - {j2735_id: 5, id: I5, lane_ids: [1, 2]}
    - {j2735_id: 6, id: I6, lane_ids: [1, 2]}
    - {j2735_id: 7, id: I7, lane_ids: [1, 2]}
    - {j2735_id: 8, id: I8, lane_ids: [1, 2]}
