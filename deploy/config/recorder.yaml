# vil-recorder configuration. Every key is required.
runtime:
  qos_file: qos/vil_qos.xml
  heartbeat_rate_hz: 1
  lockstep_timeout_s: 10
  discovery_timeout_s: 20
recorder: {}
