#pragma once

// Follows each lane-change request of the lane selector from the plan that
// first asks for a target lane to the plan where it ends, so that every
// request ends in exactly one counted outcome. A pure core: one call per
// planning cycle.

#include <optional>

namespace vil::planner {

enum class LaneChangeOutcome {
  kNone,             // no request ended in this cycle
  kCompleted,        // the ego reached the target lane
  kGapNotReachable,  // the target lane had no free space the ego could reach
  kCalledOff,        // the selector stopped asking (or the planner abandoned the change it called off)
  kSolverFailure,    // the lane-change OCP found no plan
  kSafetyRule,       // a rule held it back: too slow to start or to straddle the lanes, or it overran its time
};
const char* to_string(LaneChangeOutcome o);

// What became of the lane change in one planning cycle.
enum class LaneChangeAttempt {
  kNone,            // none tried (no request, or a request still waiting to be confirmed)
  kPlanned,         // a lane-change plan was made (started or continued)
  kHeld,            // no new plan, the ego over the line: the last one is followed on
  kArrived,         // the lane change under way reached its target lane
  kAbandoned,       // the lane change under way was abandoned, the selector having called it off
  kApproachingGap,  // no gap within the lane change's horizon; the ego adjusts its speed toward one it can reach
  kNoFreeSpace,     // ... and none it can reach
  kSolverFailed,
  kSafetyRejected,  // deferred below the starting speed, rejected for slowing between the lanes, or overdue
};

class LaneChangeRequests {
 public:
  // `requested`: the selector asks for a lane change to `target_lane` in this cycle.
  LaneChangeOutcome step(bool requested, int target_lane, LaneChangeAttempt attempt);
  // Whether the request that ended last had a lane change started (the planner committed to it).
  bool last_ended_committed() const { return last_ended_committed_; }

 private:
  struct Open {
    int target_lane = 0;
    bool under_way = false;  // a lane-change plan of this request is being followed
    bool committed = false;  // one was, at some point
    LaneChangeOutcome last_failure = LaneChangeOutcome::kNone;
  };
  // Ends the open request: its last failure, or called off if it had none.
  LaneChangeOutcome close();
  LaneChangeOutcome end(LaneChangeOutcome outcome);
  std::optional<Open> open_;
  bool last_ended_committed_ = false;
};

}  // namespace vil::planner
