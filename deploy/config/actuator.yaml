# vil-actuator configuration. Every key is required.
runtime:
  qos_file: qos/vil_qos.xml
  heartbeat_rate_hz: 1
  # Real time: sent this far into its period, off the control loops' instants (docs/deployment.md).
  heartbeat_phase_s: 0.0075
  lockstep_timeout_s: 10
  discovery_timeout_s: 20
  # Optional: start every period on a multiple of this on the steady clock (0 / absent: from the start).
  # period_grid_s: 0.01
  # Optional, for vehicle computers: the loop thread's scheduling, CPUs and
  # memory locking. Without the privilege the process warns and goes on.
  # realtime: {scheduler: fifo, priority: 80, cpus: [1], lock_memory: true}
actuator:
  loop_rate_hz: 100           # MicroAutoBox-like actuator loop
  actuation_offset_s: 0.0035    # actuate 3.5 ms into each period: a command computed from its vehicle/state is applied in it
  late_frame_retry_s: 0.0015    # real time: the vehicle's frame not in at the period's start? read again every 0.5 ms for 1.5 ms (0: off)
  can_bus: auto               # none | auto (CAN over UDP on loopback, ports from the domain) | socketcan:<if> | udp:...
  auto_engage: true           # engage as soon as READY (simulation); false: wait for an operator engage
  command_timeout_s: 0.2      # fail-safe limits
  heartbeat_timeout_s: 1.5
  can_rx_timeout_s: 0.05
  accel_min_mps2: -8.0
  accel_max_mps2: 4.0
  curvature_abs_max_1pm: 0.2
  failsafe_decel_mps2: 3.0    # minimal-risk stop
  failsafe_jerk_mps3: 5.0
  speed_disagreement_mps: 1.0    # vehicle speed against the mean wheel speed: FAILSAFE when apart
  speed_disagreement_window_s: 0.1  # by more than this (or 15 %) for this long
  drive_engage_torque_nm: 60  # coasting or braking: a wheel torque request below this coasts (drive/coast hysteresis; docs/measurements.md, "Engine restarts")
