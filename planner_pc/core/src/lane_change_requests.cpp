#include "vil/planner/lane_change_requests.hpp"

namespace vil::planner {

namespace {

LaneChangeOutcome failure_of(LaneChangeAttempt a) {
  switch (a) {
    case LaneChangeAttempt::kNoFreeSpace: return LaneChangeOutcome::kGapNotReachable;
    case LaneChangeAttempt::kSolverFailed: return LaneChangeOutcome::kSolverFailure;
    case LaneChangeAttempt::kSafetyRejected: return LaneChangeOutcome::kSafetyRule;
    default: break;
  }
  return LaneChangeOutcome::kNone;
}

}  // namespace

const char* to_string(LaneChangeOutcome o) {
  switch (o) {
    case LaneChangeOutcome::kNone: return "none";
    case LaneChangeOutcome::kCompleted: return "completed";
    case LaneChangeOutcome::kGapNotReachable: return "gap not reachable";
    case LaneChangeOutcome::kCalledOff: return "called off by the selector";
    case LaneChangeOutcome::kSolverFailure: return "solver failure";
    case LaneChangeOutcome::kSafetyRule: break;
  }
  return "safety rule";
}

LaneChangeOutcome LaneChangeRequests::end(LaneChangeOutcome outcome) {
  last_ended_committed_ = open_->committed;
  open_.reset();
  return outcome;
}

LaneChangeOutcome LaneChangeRequests::close() {
  return end(open_->last_failure == LaneChangeOutcome::kNone ? LaneChangeOutcome::kCalledOff : open_->last_failure);
}

LaneChangeOutcome LaneChangeRequests::step(bool requested, int target_lane, LaneChangeAttempt attempt) {
  LaneChangeOutcome ended = LaneChangeOutcome::kNone;
  // Another target ends the request (unless its change is under way, which
  // is followed to its end); this cycle's attempt is the next request's.
  if (open_ && !open_->under_way && requested && target_lane != open_->target_lane) ended = close();
  // A lane change under way is followed even once the selector no longer asks for it.
  if (!open_ && (requested || attempt == LaneChangeAttempt::kPlanned)) open_ = Open{target_lane};
  if (!open_) return ended;
  switch (attempt) {
    case LaneChangeAttempt::kArrived: return end(LaneChangeOutcome::kCompleted);
    case LaneChangeAttempt::kAbandoned: return end(LaneChangeOutcome::kCalledOff);
    case LaneChangeAttempt::kPlanned: open_->under_way = open_->committed = true; return ended;
    case LaneChangeAttempt::kNone:
    case LaneChangeAttempt::kHeld:
    case LaneChangeAttempt::kApproachingGap: break;
    default: open_->under_way = false; open_->last_failure = failure_of(attempt);
  }
  if (!open_->under_way && !requested) return close();
  return ended;
}

}  // namespace vil::planner
