// The drill catalogue: each fault, how it is injected, its detection bound
// and the expected response. docs/drills.md is the same list for people;
// bounds follow from deploy/config/actuator.yaml and the twin's limits.
#include "drill.hpp"

namespace vil::front {
namespace {

constexpr double kLoopS = 0.01;  // one actuator loop period (100 Hz)

DrillExpectation failsafe(std::vector<std::string> reasons, double bound_s) {
  DrillExpectation e;
  e.response = DrillResponse::kFailsafe;
  e.reasons = std::move(reasons);
  e.detection_bound_s = bound_s;
  return e;
}

DrillExpectation stays_engaged() {
  DrillExpectation e;
  e.response = DrillResponse::kStaysEngaged;
  return e;
}

DrillSpec can_drill(const std::string& name, const std::string& fault, const std::string& direction,
                    const std::string& can_fault, unsigned id, DrillExpectation e, const std::string& response) {
  DrillSpec d{name, fault, response, Injection::kCanLink, direction, can_fault, id, 0, false, false, 9.0, std::move(e)};
  return d;
}

std::vector<DrillSpec> make_catalogue() {
  std::vector<DrillSpec> c;
  const std::vector<std::string> command_lost = {"control command timeout", "control command DDS deadline missed",
                                                 "planner heartbeat lost"};
  // Command timeout 0.2 s, checked every loop.
  c.push_back({"planner_kill", "the planner PC dies (kill -9 vil-planner)",
               "FAILSAFE on the lost command stream; minimal-risk stop", Injection::kKill, "vil-planner", "", 0, 0,
               false, false, 9.0, failsafe(command_lost, 0.2 + 3 * kLoopS)});
  // The planner dies with the ego between two lanes: the minimal-risk stop steers back into a lane
  // (the lane change's target once committed to it) while it brakes. The car broken down in
  // case_broken_down.yaml makes the planner change lanes in the first seconds.
  auto in_lane = failsafe(command_lost, 0.2 + 3 * kLoopS);
  in_lane.max_standstill_offset_m = 0.5;
  DrillSpec lane_change_kill{"planner_kill_in_lane_change",
                             "the planner PC dies (kill -9 vil-planner) while the ego changes lanes",
                             "FAILSAFE on the lost command stream; a minimal-risk stop that ends within 0.5 m of a "
                             "lane's centre",
                             Injection::kKill,
                             "vil-planner",
                             "",
                             0,
                             0,
                             false,
                             false,
                             9.0,
                             in_lane};
  lane_change_kill.scenario = "scenarios/case_broken_down.yaml";
  lane_change_kill.during_lane_change = true;
  c.push_back(lane_change_kill);
  auto stop = failsafe(command_lost, 0.2 + 3 * kLoopS);
  stop.recovery = true;
  stop.recovery_bound_s = 3.0;
  c.push_back({"planner_stop", "the planner PC hangs (SIGSTOP vil-planner), then resumes (SIGCONT)",
               "FAILSAFE and a stop; after SIGCONT an operator reset, then the operator's engage, re-engage",
               Injection::kStop, "vil-planner", "", 0, 0, false, false, 12.0, stop});
  auto reset_only = stop;
  reset_only.operator_engages = false;
  c.push_back({"reset_without_engage", "the planner PC hangs and resumes; the operator resets and does not engage",
               "FAILSAFE and a stop; after the reset the unit waits in READY: no authority without an engage",
               Injection::kStop, "vil-planner", "", 0, 0, false, false, 12.0, reset_only});
  // The twin takes the virtual vehicle with it: the actuator unit hears no sensor frame for 50 ms
  // after the last one, which left up to one frame period (10 ms) before the fault.
  constexpr double kCanSilentS = 0.05 + 0.01 + 3 * kLoopS;
  auto twin = failsafe({"CAN receive timeout"}, kCanSilentS);
  twin.vehicle_observable = false;
  c.push_back({"twin_kill", "the twin and its virtual vehicle die (kill -9 vil-twin)",
               "FAILSAFE on the CAN receive timeout", Injection::kKill, "vil-twin", "", 0, 0, false, false, 4.0, twin});
  // The vehicle's by-wire watchdog (100 ms) brakes and reports ActuatorFault on STEER_DRIVER.
  c.push_back(can_drill("can_silence_commands", "the actuator unit's frames no longer reach the vehicle",
                        "actuator->vehicle", "silence", 0, failsafe({"vehicle actuator fault"}, 0.1 + 5 * kLoopS),
                        "the vehicle's watchdog stops the car; the actuator unit goes FAILSAFE on its fault report"));
  c.push_back(can_drill("can_silence_sensors", "the vehicle's frames no longer reach the actuator unit",
                        "vehicle->actuator", "silence", 0, failsafe({"CAN receive timeout"}, kCanSilentS),
                        "FAILSAFE on the CAN receive timeout; minimal-risk stop"));
  // A second corrupt frame within the end-to-end check's 3 s window latches FAILSAFE; VEHICLE_DYNAMICS
  // comes every 10 ms, so the bound is the first frame the injector alters, the second one, and a loop
  // each side.
  constexpr unsigned kVehicleDynamics = 513;
  c.push_back(can_drill("can_frozen_counter", "VEHICLE_DYNAMICS' alive counter freezes", "vehicle->actuator",
                        "frozen_counter", kVehicleDynamics, failsafe({"CAN bad alive counter"}, 5 * kLoopS),
                        "FAILSAFE on the second bad counter; minimal-risk stop"));
  c.push_back(can_drill("can_bad_checksum", "VEHICLE_DYNAMICS' checksum is wrong", "vehicle->actuator", "bad_checksum",
                        kVehicleDynamics, failsafe({"CAN bad checksum"}, 5 * kLoopS),
                        "FAILSAFE on the second bad checksum; minimal-risk stop"));
  auto spaced = can_drill("can_spaced_corruption", "one VEHICLE_DYNAMICS frame in every 1.5 s has a wrong checksum",
                          "vehicle->actuator", "spaced_bad_checksum", kVehicleDynamics,
                          failsafe({"CAN bad checksum"}, 1.5 + 2 * 0.01 + 3 * kLoopS),
                          "DEGRADED at the first corrupt frame (authority kept); FAILSAFE at the second, 1.5 s "
                          "later, within the 3 s window; minimal-risk stop");
  spaced.magnitude = 1500;
  c.push_back(spaced);
  c.push_back(can_drill(
      "can_counter_error_then_silence", "one VEHICLE_DYNAMICS frame's counter jumps, then the message falls silent",
      "vehicle->actuator", "bad_counter_then_silence", kVehicleDynamics, failsafe({"CAN receive timeout"}, kCanSilentS),
      "the tolerated counter error buys no time: FAILSAFE on the receive timeout, 50 ms after "
      "the last good frame; minimal-risk stop"));
  c.push_back(can_drill("can_wrong_length", "VEHICLE_DYNAMICS arrives one byte short", "vehicle->actuator",
                        "wrong_length", kVehicleDynamics, failsafe({"CAN bad checksum"}, 5 * kLoopS),
                        "FAILSAFE on the second malformed frame; minimal-risk stop"));
  // The actuator unit's receive timeout is 50 ms: a 20 ms delay leaves a 30 ms gap at its onset and
  // is then only latency; a 200 ms delay is a 210 ms silence first.
  auto delay_20 = can_drill("can_delay_sensors_20ms", "the vehicle's frames reach the actuator unit 20 ms late",
                            "vehicle->actuator", "delay", 0, stays_engaged(),
                            "within the receive timeout: the actuator unit stays ENGAGED");
  delay_20.magnitude = 20;
  c.push_back(delay_20);
  auto delay_200 = can_drill("can_delay_sensors_200ms", "the vehicle's frames reach the actuator unit 200 ms late",
                             "vehicle->actuator", "delay", 0, failsafe({"CAN receive timeout"}, kCanSilentS),
                             "FAILSAFE on the receive timeout at the delay's onset; minimal-risk stop");
  delay_200.magnitude = 200;
  c.push_back(delay_200);
  // Detected once the true speed has moved 1 m/s (or 15 %) from the stuck one, for 100 ms: how soon
  // depends on the drive; the closed loop on a frozen speed moves it within seconds.
  // The drive may reach 14 m/s before it is detected, and the stop's own bound (detection 4 s, 14 / 3 s
  // of braking, the jerk ramp, the margin) then ends after the usual 9 s: watch for 12.
  auto stuck_speed =
      can_drill("can_stuck_vehicle_speed", "VEHICLE_DYNAMICS' signals stick (counter and checksum still valid)",
                "vehicle->actuator", "stuck_values", kVehicleDynamics, failsafe({"vehicle speed implausible"}, 4.0),
                "FAILSAFE when vehicle and wheel speeds disagree; an open-loop minimal-risk stop");
  stuck_speed.observe_s = 12.0;
  c.push_back(stuck_speed);
  c.push_back({"dds_loss_30", "30 % of the planner's outgoing DDS data is lost (control/command among it)",
               "reliable QoS repairs the loss within the command timeout: the actuator unit stays ENGAGED",
               Injection::kDdsLoss, "vil-planner", "", 0, 30, false, false, 9.0, stays_engaged()});
  c.push_back({"rogue_nan_command", "a rogue participant publishes NaN control commands",
               "FAILSAFE on the first NaN command; minimal-risk stop", Injection::kRogueCommand, "vil-actuator", "", 0,
               0, false, false, 9.0, failsafe({"NaN or infinite command"}, 3 * kLoopS)});
  c.push_back({"rogue_out_of_range_command", "a rogue participant publishes commands of 50 m/s^2",
               "FAILSAFE on the first command outside the envelope (accel_max_mps2 4); minimal-risk stop",
               Injection::kRogueCommand, "vil-actuator", "", 0, 50, false, false, 9.0,
               failsafe({"command out of envelope"}, 3 * kLoopS)});
  auto stale_command = failsafe({"stale command timestamp"}, 3 * kLoopS);
  DrillSpec rogue_stale{"rogue_stale_command",
                        "a rogue participant publishes plausible commands stamped 1 s ago",
                        "FAILSAFE on the first command older than 0.3 s; minimal-risk stop",
                        Injection::kRogueCommand,
                        "vil-actuator",
                        "",
                        0,
                        1,
                        false,
                        false,
                        9.0,
                        stale_command};
  rogue_stale.stamp_age_s = 1.0;
  c.push_back(rogue_stale);
  auto future = rogue_stale;
  future.name = "rogue_future_command";
  future.fault = "a rogue participant publishes plausible commands stamped 1 s ahead";
  future.response = "FAILSAFE on the first command stamped more than 0.1 s ahead, never applied; minimal-risk stop";
  future.expect.reasons = {"command stamped in the future"};
  future.stamp_age_s = -1.0;
  c.push_back(future);
  auto foreign = rogue_stale;
  foreign.name = "rogue_plausible_command";
  foreign.fault = "a rogue participant publishes plausible, freshly stamped commands";
  foreign.response =
      "FAILSAFE on the first command whose writer is not the topic table's (vil-planner), never applied; "
      "minimal-risk stop";
  foreign.expect.reasons = {"command from an unexpected source"};
  foreign.stamp_age_s = 0.0;
  c.push_back(foreign);
  auto burst = stays_engaged();
  burst.spat_stays_available = true;
  burst.min_rejected_packets = 500;
  c.push_back({"j2735_malformed_burst", "500 malformed J2735 packets reach the DSRC adapter",
               "every one counted and dropped; spat/actual keeps flowing; the light stays available",
               Injection::kJ2735Burst, "vil-spat-ingest", "", 0, 500, true, false, 5.0, burst});
  DrillExpectation stale;
  stale.response = DrillResponse::kSpatUnavailable;
  stale.detection_bound_s = 1.0 + 0.25;  // the twin's 1 s stale limit, at its SUMO step
  c.push_back({"stale_spat", "the roadside unit falls silent (kill -9 vil-rsu)",
               "the actual light's SPaT goes unavailable after 1 s; the stack drives on", Injection::kStopSpatFeed,
               "vil-rsu", "", 0, 0, true, false, 4.0, stale});
  // Every SPaT stamped 120 s ahead is refused (2 s tolerance) from the first one after the jump.
  auto jump = stale;
  jump.min_rejected_packets = 10;
  c.push_back({"rsu_clock_jump", "the roadside unit's UTC clock steps 120 s ahead (a GNSS or NTP step)",
               "its SPaT is refused as off-time and counted; the light goes unavailable after 1 s; the stack drives on",
               Injection::kClockJump, "vil-rsu", "", 0, 120, true, false, 4.0, jump});
  auto partition = failsafe(command_lost, 0.2 + 3 * kLoopS);
  partition.recovery = true;
  partition.recovery_bound_s = 3.0;
  partition.cut_off_source = "vil-planner";
  DrillSpec p{"planner_partition",
              "the planner PC's network goes down (ip link set eth0 down in rugged-pc)",
              "FAILSAFE and a stop; with the link back an operator reset, then the operator's engage, re-engage",
              Injection::kPartition,
              "rugged-pc",
              "",
              0,
              0,
              false,
              true,
              12.0,
              partition};
  c.push_back(p);
  return c;
}

}  // namespace

const std::vector<DrillSpec>& drill_catalogue() {
  static const std::vector<DrillSpec> catalogue = make_catalogue();
  return catalogue;
}

}  // namespace vil::front
