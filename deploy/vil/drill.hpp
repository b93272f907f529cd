#pragma once

#include <string>
#include <vector>

#include "drill_verdict.hpp"

namespace vil::front {

// How a drill injects its fault, from outside the victim wherever possible.
enum class Injection {
  kKill,          // SIGKILL to `target`
  kStop,          // SIGSTOP to `target` (SIGCONT and an operator reset are the recovery)
  kCanLink,       // the injector on the CAN link alters or drops frames
  kDdsLoss,       // `target` starts on Fast DDS's lossy test transport
  kRogueCommand,  // another participant publishes NaN control commands
  kJ2735Burst,    // malformed UDP packets to the DSRC adapter
  kPartition,     // `target`'s namespace loses its link (three computers; link up and a reset recover)
  kStopSpatFeed,  // the roadside unit dies
  kClockJump,     // the roadside unit's UTC clock steps `magnitude` s (libfaketime under vil-rsu)
};

struct DrillSpec {
  std::string name;
  std::string fault;     // what fails, in words
  std::string response;  // what the stack must do, in words
  Injection injection = Injection::kKill;
  std::string target;     // process, or "vehicle->actuator" / "actuator->vehicle" on the CAN link
  std::string can_fault;  // kCanLink: a can::CanFault name (silence, stuck_values, delay, ...)
  unsigned can_id = 0;    // kCanLink: only this frame id (0: all)
  // kDdsLoss: percent; kJ2735Burst: packets; kRogueCommand: accel, 0 = NaN;
  // kCanLink with delay or spaced_bad_checksum: milliseconds; kClockJump: seconds.
  int magnitude = 0;
  bool spat_feed = false;  // the run includes vil-rsu and vil-spat-ingest (I1 actual)
  // The processes run on the three computers of deploy/netns/three_computers.sh
  // (DDS over UDP; the drill itself joins from "laptop").
  bool three_computers = false;
  double observe_s = 9.0;  // after the fault
  DrillExpectation expect;
  double stamp_age_s = 0.0;  // kRogueCommand: the commands are stamped this long ago (< 0: ahead)
  // The scenario the twin drives (relative to deploy/); empty: scenarios/short.yaml, or
  // scenarios/short_actual.yaml with spat_feed.
  std::string scenario = {};
  // The fault is injected while a lane change is underway (the ego at least
  // kLaneChangeOffsetM from its lane's centre) instead of in steady driving.
  bool during_lane_change = false;
};

const std::vector<DrillSpec>& drill_catalogue();

struct DrillArgs {
  std::vector<std::string> names;
  bool all = false;
  bool list = false;
  std::string dir;   // recordings, logs and summaries (default: a fresh folder under /tmp)
  std::string json;  // verdicts as JSON
};

int cmd_drill(const DrillArgs& args);

}  // namespace vil::front
