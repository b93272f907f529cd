# vil-actuator configuration. Every key is required.
runtime:
  qos_file: qos/vil_qos.xml
  heartbeat_rate_hz: 1
  lockstep_timeout_s: 10
  discovery_timeout_s: 20
actuator:
  loop_rate_hz: 100         # MicroAutoBox-like actuator loop
  command_timeout_s: 0.2
  accel_min_mps2: -8.0
  accel_max_mps2: 4.0
  curvature_abs_max_1pm: 0.2
