# vil-actuator configuration. Every key is required.
runtime:
  qos_file: qos/vil_qos.xml  # QoS profiles of every topic and the transports (relative to deploy/)
  heartbeat_rate_hz: 1  # health/heartbeat, with the process's state and counters
  # Real time: sent this far into its period, off the control loops' instants (docs/deployment.md).
  heartbeat_phase_s: 0.0075
  lockstep_timeout_s: 10  # lockstep: a tick's samples or acks missing this long end the run (exit 3)
  discovery_timeout_s: 20  # start-up: peers not matched within this end the run (exit 4)
  transport: default        # default (shared memory and UDPv4) | shm | udp; --transport overrides it
  period_grid_s: 0           # real time: > 0 starts every period on a multiple of this on the steady clock; 0: from the start
  # Optional, for vehicle computers: the loop thread's scheduling, CPUs and
  # memory locking. Without the privilege the process warns and goes on.
  # realtime: {scheduler: fifo, priority: 80, cpus: [1], lock_memory: true}
actuator:
  loop_rate_hz: 100           # MicroAutoBox-like actuator loop
  actuation_offset_s: 0.0035    # actuate 3.5 ms into each period: a command computed from its vehicle/state is applied in it
  late_frame_retry_s: 0.0015    # real time: the vehicle's frame not in at the period's start? read again every 0.5 ms for 1.5 ms (0: off)
  can_bus: auto               # none | auto (CAN over UDP on loopback, ports from the domain) | socketcan:<if> | udp:...
  # true: the first engagement after start is automatic (simulation); after any fault, driver
  # override or reset only an operator's engage (vil operator engage) returns authority.
  # false: every engagement waits for the operator.
  auto_engage: true
  # The fail-safe's limits (safety::SafetyLimits).
  limits:
    command_timeout_s: 0.2      # no control command for this long: fail safe
    stale_stamp_s: 0.3          # a command stamped longer ago than this on arrival is refused
    future_stamp_s: 0.1         # or stamped further ahead: the vehicle computers' clocks agree within this
    heartbeat_timeout_s: 1.5  # the planner's heartbeat missing this long: fail safe
    can_rx_timeout_cycles: 5    # a CAN message is missing after 5 of its cycle times (the DBC's): 50 ms at 100 Hz, 500 ms at 10 Hz
    # Each received CAN message's end-to-end check (the AUTOSAR E2E state machine): the outcomes of
    # the checks of the last window_s (one per loop step) are kept and counted. Authority needs every
    # message VALID; a VALID one with errors in its window is DEGRADED (authority kept, last good values held).
    can_e2e:
      window_s: 3.0             # the tolerated error rate is max_error_valid per 3 s: spaced corruption is a failing link
      min_ok_init: 2            # two good frames in a row show the alive counter advancing
      max_error_init: 0         # an error before the message was ever valid: the link is not fit to start on
      min_ok_valid: 1           # VALID needs a good frame in the window (the receive timeout catches silence first)
      max_error_valid: 1        # one corrupt frame (an EMC burst) tolerated; a second within 3 s is not
      min_ok_invalid: 2         # back to VALID (INIT and READY only: FAILSAFE latches) on two good frames
      max_error_invalid: 0      # and once the errors have left the window
      max_delta_counter: 2      # the frame after a corrupt one may skip one counter value: the loss is already counted
    # The control command's end-to-end check, on the newest command of each loop step: stamped within
    # stale_stamp_s and future_stamp_s of the unit's clock and after the last accepted one, from the
    # topic table's writer (vil-planner), its sequence number 1 to max_delta_sequence past the last
    # accepted one's. A refused command is never applied.
    command_e2e:
      window_s: 0.01            # one step: a refused command is a fault at once, the next good one clears it (INIT, READY)
      min_ok_init: 1            # one good command starts the check: the heartbeat, the timeout and the engage watch the rest
      max_error_init: 0  # errors tolerated before the message was ever valid
      min_ok_valid: 0           # the steps between commands (20 Hz against 100 Hz) have none: silence is the timeout's
      max_error_valid: 0        # none tolerated: over a reliable DDS link a wrong command is a sender's or an attacker's
      min_ok_invalid: 1  # good checks that make an invalid message valid again
      max_error_invalid: 0  # errors in the window that keep it invalid
      max_delta_sequence: 4     # the commands the planner sends within command_timeout_s at 20 Hz: more lost, the timeout fires
    accel_min_mps2: -8.0  # a command below this is refused (implausible)
    accel_max_mps2: 4.0  # a command above this is refused (implausible)
    curvature_abs_max_1pm: 0.2  # a command steering tighter than this is refused
    standstill_speed_mps: 0.1   # an operator reset clears FAILSAFE only below this speed
    speed_disagreement_mps: 1.0    # vehicle speed against the mean wheel speed: FAILSAFE when apart by more than this
    speed_disagreement_ratio: 0.15    # or by more than this share of the larger speed
    speed_disagreement_window_s: 0.1  # for this long
  # The minimal-risk stop (safety::StopProfileLimits).
  stop:
    decel_mps2: 3.0    # the deceleration the stop reaches and holds
    jerk_mps3: 5.0  # the minimal-risk stop's jerk limit
    hold_decel_mps2: 1.0  # standstill hold of the closed-loop stop
    # The stop steers to the centre of the lane the planner gave with the last accepted command (its own, or
    # a lane change's target once the car is committed to it), dead-reckoned on the vehicle's speed and yaw rate.
    off_centre_m: 0.5            # farther than this from that centre, the stop brakes at no more than
    off_centre_decel_mps2: 1.5   # ... this: from 5 m/s at 3 m/s^2 it is 6 m long, too short to steer 1.7 m
  # Its steering back to that centre (safety::LaneHoldLimits).
  lane_hold:
    correction_time_s: 0.6  # an offset is corrected critically damped with this time constant
    correction_min_length_m: 1.0  # ... over no less than this distance
    lateral_accel_max_mps2: 3.0  # and within this lateral acceleration (the paper's lane-change bound)
  # The actuator controller (control::LongitudinalParams).
  longitudinal:
    drive_engage_nm: 60  # coasting or braking: a wheel torque request below this coasts (drive/coast hysteresis; docs/measurements.md, "Engine restarts")
