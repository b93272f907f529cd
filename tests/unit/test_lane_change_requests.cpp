// Every lane-change request of the selector ends in exactly one counted
// outcome (issue 37): sequences of planning cycles, each with what the
// selector asked and what became of the attempt.
#include <gtest/gtest.h>

#include <vector>

#include "vil/planner/lane_change_requests.hpp"

using vil::planner::LaneChangeAttempt;
using vil::planner::LaneChangeOutcome;
using vil::planner::LaneChangeRequests;

namespace {

struct Cycle {
  bool requested;
  int target_lane;
  LaneChangeAttempt attempt;
};

// The outcomes that ended, in order.
std::vector<LaneChangeOutcome> run(const std::vector<Cycle>& cycles) {
  LaneChangeRequests requests;
  std::vector<LaneChangeOutcome> ended;
  for (const auto& c : cycles) {
    const auto o = requests.step(c.requested, c.target_lane, c.attempt);
    if (o != LaneChangeOutcome::kNone) ended.push_back(o);
  }
  return ended;
}

constexpr auto kNone = LaneChangeAttempt::kNone;
constexpr auto kPlanned = LaneChangeAttempt::kPlanned;

}  // namespace

TEST(LaneChangeRequests, APlannedChangeThatArrivesIsCompletedOnce) {
  EXPECT_EQ(run({{true, 1, kPlanned},
                 {true, 1, kPlanned},
                 {false, 1, kPlanned},  // the selector is content before the car is across
                 {false, 0, LaneChangeAttempt::kArrived},
                 {false, 1, kNone}}),
            (std::vector<LaneChangeOutcome>{LaneChangeOutcome::kCompleted}));
}

TEST(LaneChangeRequests, NoGapUntilTheSelectorStopsAskingIsAGapNotReached) {
  EXPECT_EQ(
      run({{true, 1, LaneChangeAttempt::kNoFreeSpace}, {true, 1, LaneChangeAttempt::kNoFreeSpace}, {false, 0, kNone}}),
      (std::vector<LaneChangeOutcome>{LaneChangeOutcome::kGapNotReachable}));
}

TEST(LaneChangeRequests, TheLastFailureBeforeTheRequestEndsNamesIt) {
  EXPECT_EQ(
      run({{true, 1, LaneChangeAttempt::kNoFreeSpace}, {true, 1, LaneChangeAttempt::kSolverFailed}, {false, 0, kNone}}),
      (std::vector<LaneChangeOutcome>{LaneChangeOutcome::kSolverFailure}));
  EXPECT_EQ(run({{true, 1, LaneChangeAttempt::kSafetyRejected}, {false, 0, kNone}}),
            (std::vector<LaneChangeOutcome>{LaneChangeOutcome::kSafetyRule}));
}

TEST(LaneChangeRequests, ARequestDroppedBeforeAnyAttemptOrAbandonedIsCalledOff) {
  EXPECT_EQ(run({{true, 1, kNone}, {true, 1, kNone}, {false, 0, kNone}}),
            (std::vector<LaneChangeOutcome>{LaneChangeOutcome::kCalledOff}));
  EXPECT_EQ(run({{true, 1, kPlanned}, {false, 0, LaneChangeAttempt::kAbandoned}, {false, 0, kNone}}),
            (std::vector<LaneChangeOutcome>{LaneChangeOutcome::kCalledOff}));
}

TEST(LaneChangeRequests, AFailedAttemptStillAskedForIsRetriedAndCanComplete) {
  EXPECT_EQ(run({{true, 1, LaneChangeAttempt::kNoFreeSpace},
                 {true, 1, kPlanned},
                 {true, 1, LaneChangeAttempt::kSolverFailed},  // the change under way lost its plan
                 {true, 1, kPlanned},
                 {false, 1, LaneChangeAttempt::kArrived}}),
            (std::vector<LaneChangeOutcome>{LaneChangeOutcome::kCompleted}));
}

TEST(LaneChangeRequests, AnotherTargetEndsTheRequestAndStartsTheNext) {
  EXPECT_EQ(
      run({{true, 1, LaneChangeAttempt::kNoFreeSpace}, {true, 2, LaneChangeAttempt::kNoFreeSpace}, {false, 0, kNone}}),
      (std::vector<LaneChangeOutcome>{LaneChangeOutcome::kGapNotReachable, LaneChangeOutcome::kGapNotReachable}));
}

TEST(LaneChangeRequests, NoRequestNoOutcome) {
  EXPECT_TRUE(run({{false, 0, kNone}, {false, 0, kNone}}).empty());
}

TEST(LaneChangeRequests, ApproachingAGapKeepsTheRequestOpenAndOnlyAStartedChangeIsCommitted) {
  LaneChangeRequests requests;
  EXPECT_EQ(requests.step(true, 1, LaneChangeAttempt::kApproachingGap), LaneChangeOutcome::kNone);
  EXPECT_EQ(requests.step(true, 1, LaneChangeAttempt::kApproachingGap), LaneChangeOutcome::kNone);
  EXPECT_EQ(requests.step(true, 1, kPlanned), LaneChangeOutcome::kNone);
  EXPECT_EQ(requests.step(true, 1, LaneChangeAttempt::kArrived), LaneChangeOutcome::kCompleted);
  EXPECT_TRUE(requests.last_ended_committed());
  EXPECT_EQ(requests.step(true, 0, LaneChangeAttempt::kApproachingGap), LaneChangeOutcome::kNone);
  EXPECT_EQ(requests.step(false, 0, kNone), LaneChangeOutcome::kCalledOff) << "the gap was never reached";
  EXPECT_FALSE(requests.last_ended_committed());
  // A change that started and then lost its gap was committed to and not completed.
  EXPECT_EQ(requests.step(true, 1, kPlanned), LaneChangeOutcome::kNone);
  EXPECT_EQ(requests.step(true, 1, LaneChangeAttempt::kNoFreeSpace), LaneChangeOutcome::kNone);
  EXPECT_EQ(requests.step(false, 1, kNone), LaneChangeOutcome::kGapNotReachable);
  EXPECT_TRUE(requests.last_ended_committed());
}

TEST(LaneChangeRequests, AHeldPlanKeepsTheChangeUnderWayEvenOnceTheSelectorStopsAsking) {
  EXPECT_EQ(run({{true, 1, kPlanned},
                 {false, 0, LaneChangeAttempt::kHeld},
                 {false, 0, LaneChangeAttempt::kHeld},
                 {false, 0, LaneChangeAttempt::kArrived}}),
            std::vector<LaneChangeOutcome>{LaneChangeOutcome::kCompleted});
}
