# vil-twin configuration. Every key is required; paths are relative to deploy/.
runtime:
  qos_file: qos/vil_qos.xml  # QoS profiles of every topic and the transports (relative to deploy/)
  heartbeat_rate_hz: 1  # health/heartbeat, with the process's state and counters
  # Real time: sent this far into its period, off the control loops' instants (docs/deployment.md).
  heartbeat_phase_s: 0.0075
  lockstep_timeout_s: 10  # lockstep: a tick's samples or acks missing this long end the run (exit 3)
  discovery_timeout_s: 20  # start-up: peers not matched within this end the run (exit 4)
  transport: default        # default (shared memory and UDPv4) | shm | udp; --transport overrides it
  period_grid_s: 0           # real time: > 0 starts every period on a multiple of this on the steady clock; 0: from the start
twin:
  scenario: scenarios/default.yaml  # the scenario YAML (network, demand, route, intersections)
  seed: 1  # SUMO's random seed (with demand_scale: the traffic of a run)
  demand_scale: 1.0         # SUMO's --scale of the scenario's demand (each vehicle kept or dropped with the seed)
  lockstep_step_s: 0.01     # lockstep tick; the finest loop rate of the run (actuator 100 Hz)
  spat_rate_hz: 10  # spat from SUMO's lights
  localization:             # dGPS-like fix of the ego (an RTK/INS unit such as the paper's dGPS gives 100 Hz)
    rate_hz: 100  # the fix's rate
    position_noise_m: 0.0   # standard deviation of white noise on s and the lateral position
    heading_noise_rad: 0.0  # standard deviation of white noise on the heading
  vehicle_range_m: 150      # surrounding vehicles published within this distance of the ego
  vehicle_link: can         # can: virtual vehicle driven by the actuator unit over CAN; none: ego at constant speed
  can_bus: auto             # auto: CAN over UDP on loopback, ports from the domain; or socketcan:vcan0, udp:...
  end_run_at_route_end: true  # the run ends when the ego has driven the scenario's route_length_m
  vehicle_rate_hz: 100      # CAN frame rate; the vehicle integrates at 1 ms inside each period
  world_phase_s: 0.005      # real time: SUMO steps this far into the vehicle's period, apart from localization
  # SUMO steps at the scenario's sumo_step_s; localization and world/vehicles follow every step.
  sumo:
    backend: libsumo        # libsumo: SUMO inside vil-twin; libtraci: SUMO as its own process over TraCI
    binary: ""              # libtraci: start this binary (sumo, or sumo-gui to watch); "" = connect to `port`
    host: localhost         # libtraci, connecting: where SUMO listens (started with --remote-port)
    port: 0                 # libtraci: 0 = any free port when starting `binary`
