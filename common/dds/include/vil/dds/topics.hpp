#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace vil::dds {

// The contract between the processes: every topic, its type, who writes it
// and who reads it. QoS for each topic is the profile of the same name in
// deploy/qos/vil_qos.xml. The lockstep start-up handshake uses the reader
// lists to know how many readers a writer must have matched before the run
// may begin; the recorder reads every topic in addition.
struct TopicSpec {
  std::string_view name;
  std::string_view type_name;
  std::string_view writer;
  std::string_view readers;  // comma-separated process names
};

namespace topic {
constexpr std::string_view kClockTick = "clock/tick";
constexpr std::string_view kClockAck = "clock/ack";
constexpr std::string_view kLocalization = "localization";
constexpr std::string_view kWorldVehicles = "world/vehicles";
constexpr std::string_view kSpat = "spat";
constexpr std::string_view kSpatActual = "spat/actual";
constexpr std::string_view kRouteMap = "map/route";
constexpr std::string_view kTrajectory = "plan/trajectory";
constexpr std::string_view kLaneDecision = "plan/lane_decision";
constexpr std::string_view kControlCommand = "control/command";
constexpr std::string_view kVehicleState = "vehicle/state";
constexpr std::string_view kEnergyMeasurement = "energy/measurement";
constexpr std::string_view kActuatorStatus = "actuator/status";
constexpr std::string_view kHeartbeat = "health/heartbeat";
constexpr std::string_view kFaultInjection = "fault/injection";
constexpr std::string_view kOperatorRequest = "operator/request";
}  // namespace topic

namespace process {
constexpr std::string_view kTwin = "vil-twin";
constexpr std::string_view kPlanner = "vil-planner";
constexpr std::string_view kActuator = "vil-actuator";
constexpr std::string_view kRecorder = "vil-recorder";
constexpr std::string_view kSpatIngest = "vil-spat-ingest";
constexpr std::string_view kOperator = "vil";  // the operator's front door
constexpr std::string_view kAnyProcess = "*";
// Every process of the project that joins a domain.
inline constexpr std::string_view kAll[] = {kTwin, kPlanner, kActuator, kRecorder, kSpatIngest, kOperator};
}  // namespace process

// clang-format off
inline constexpr TopicSpec kTopics[] = {
  {topic::kClockTick,         "vil::msg::ClockTick",         process::kTwin,       "vil-planner,vil-actuator"},
  {topic::kClockAck,          "vil::msg::ClockAck",          process::kAnyProcess, "vil-twin"},
  {topic::kLocalization,      "vil::msg::Localization",      process::kTwin,       "vil-planner"},
  {topic::kWorldVehicles,     "vil::msg::WorldVehicles",     process::kTwin,       "vil-planner"},
  {topic::kSpat,              "vil::msg::Spat",              process::kTwin,       "vil-planner"},
  {topic::kSpatActual,        "vil::msg::Spat",              process::kSpatIngest, "vil-twin"},
  {topic::kRouteMap,          "vil::msg::RouteMap",          process::kTwin,       "vil-planner"},
  {topic::kTrajectory,        "vil::msg::Trajectory",        process::kPlanner,    "vil-actuator"},
  {topic::kLaneDecision,      "vil::msg::LaneDecision",      process::kPlanner,    ""},
  {topic::kControlCommand,    "vil::msg::ControlCommand",    process::kPlanner,    "vil-actuator"},
  {topic::kVehicleState,      "vil::msg::VehicleState",      process::kActuator,   "vil-planner"},
  {topic::kEnergyMeasurement, "vil::msg::EnergyMeasurement", process::kActuator,   ""},
  {topic::kActuatorStatus,    "vil::msg::ActuatorStatus",    process::kActuator,   "vil-planner"},
  {topic::kHeartbeat,         "vil::msg::Heartbeat",         process::kAnyProcess, "vil-twin,vil-planner,vil-actuator"},
  {topic::kFaultInjection,    "vil::msg::FaultInjection",    process::kAnyProcess, "vil-twin,vil-planner,vil-actuator"},
  {topic::kOperatorRequest,   "vil::msg::OperatorRequest",   process::kOperator,   "vil-actuator"},
};
// clang-format on

// The DDS partition process `process` writes in besides the default one, so
// that a reader can leave out that process's writers (Participant::peer_reader).
std::string process_partition(std::string_view process);

const TopicSpec* find_topic(std::string_view name);
// Does `process` read `spec` (the recorder reads every topic)?
bool reads_topic(const TopicSpec& spec, std::string_view process);
// How many of a lockstep run's processes write `spec`: its writer if it is
// one of them; every one the heartbeat; every one but the time master
// (the twin) clock/ack; none fault/injection, which comes from outside.
// `left_out`, when one of them, is not counted (a peer reader's own process).
int writers_in_run(const TopicSpec& spec, const std::vector<std::string>& run_processes,
                   std::string_view left_out = {});

}  // namespace vil::dds
