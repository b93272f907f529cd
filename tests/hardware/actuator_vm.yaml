# vil-actuator for the hardware tier: the shipped configuration with its
# timeouts widened for software emulation (qemu without KVM runs about ten
# times slower than the host; DESIGN.md). Only the bounds differ.
runtime:
  qos_file: qos/vil_qos.xml
  heartbeat_rate_hz: 1
  lockstep_timeout_s: 10
  discovery_timeout_s: 20
actuator:
  loop_rate_hz: 100
  actuation_offset_s: 0.0035    # actuate 3.5 ms into each period: a command computed from its vehicle/state is applied in it
  late_frame_retry_s: 0.0015    # real time: the vehicle's frame not in at the period's start? read again every 0.5 ms for 1.5 ms (0: off)
  can_bus: auto
  auto_engage: true
  command_timeout_s: 0.5
  heartbeat_timeout_s: 3.0
  can_rx_timeout_s: 0.25
  accel_min_mps2: -8.0
  accel_max_mps2: 4.0
  curvature_abs_max_1pm: 0.2
  failsafe_decel_mps2: 3.0
  failsafe_jerk_mps3: 5.0
  speed_disagreement_mps: 1.0    # vehicle speed against the mean wheel speed: FAILSAFE when apart
  speed_disagreement_window_s: 0.1  # by more than this (or 15 %) for this long
  drive_engage_torque_nm: 60
