# vil-planner configuration. Every key is required.
runtime:
  qos_file: qos/vil_qos.xml
  heartbeat_rate_hz: 1
  lockstep_timeout_s: 10
  discovery_timeout_s: 20
planner:
  planner_rate_hz: 1        # paper: trajectory planner at 1 Hz
  control_rate_hz: 20       # tracking controller
  speed_limit_mps: 13.9
  speed_gain_1ps: 0.5
  accel_max_mps2: 1.5
  decel_max_mps2: 2.0
