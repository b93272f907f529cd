#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "vil/lockstep/watermarks.hpp"

namespace {

using Ref = vil::lockstep::SampleRef;

// The accessors of an IDL-generated ClockTick that works_on_tick reads.
struct Tick {
  std::uint64_t number = 0;
  bool closing = false;
  std::vector<std::string> listed;
  std::uint64_t tick() const { return number; }
  bool final_tick() const { return closing; }
  const std::vector<std::string>& working() const { return listed; }
};

using vil::lockstep::first_tick_at_or_after;
using vil::lockstep::raise_watermark;
using vil::lockstep::works_on_tick;

TEST(LockstepWatermarks, KeepsTheNewestSampleOfEachSourceAndTopic) {
  std::vector<Ref> marks;
  raise_watermark(marks, Ref{"localization", "vil-twin", 4});
  raise_watermark(marks, Ref{"localization", "vil-twin", 5});
  raise_watermark(marks, Ref{"localization", "vil-twin", 3});  // an older ack arriving late changes nothing
  ASSERT_EQ(marks.size(), 1u);
  EXPECT_EQ(marks[0].sequence_number, 5u);
}

TEST(LockstepWatermarks, IsSortedBySourceThenTopicWhateverTheOrderOfArrival) {
  std::vector<Ref> a;
  std::vector<Ref> b;
  const std::vector<Ref> refs = {{"vehicle/state", "vil-actuator", 1},
                                 {"localization", "vil-twin", 1},
                                 {"health/heartbeat", "vil-actuator", 1},
                                 {"control/command", "vil-planner", 1}};
  for (const auto& r : refs) raise_watermark(a, r);
  for (auto it = refs.rbegin(); it != refs.rend(); ++it) raise_watermark(b, *it);
  ASSERT_EQ(a.size(), 4u);
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].source, b[i].source);
    EXPECT_EQ(a[i].topic, b[i].topic);
  }
  EXPECT_EQ(a[0].topic, "health/heartbeat");
  EXPECT_EQ(a[1].topic, "vehicle/state");
  EXPECT_EQ(a[2].source, "vil-planner");
  EXPECT_EQ(a[3].source, "vil-twin");
}

TEST(LockstepWatermarks, ATaskDueBetweenTicksRunsInTheNextTick) {
  constexpr std::int64_t kStep = 10'000'000;
  EXPECT_EQ(first_tick_at_or_after(0, kStep), 0u);
  EXPECT_EQ(first_tick_at_or_after(50'000'000, kStep), 5u);  // exactly on a tick
  EXPECT_EQ(first_tick_at_or_after(50'000'001, kStep), 6u);
  EXPECT_EQ(first_tick_at_or_after(3'000'000, kStep), 1u);  // a phase inside the first period
}

TEST(LockstepWatermarks, AProcessWorksOnTheTicksThatListItAndOnTheFirstAndLast) {
  const std::string planner = "vil-planner";
  EXPECT_TRUE(works_on_tick(Tick{7, false, {"vil-actuator", "vil-planner"}}, planner));
  EXPECT_FALSE(works_on_tick(Tick{8, false, {"vil-actuator"}}, planner));
  EXPECT_FALSE(works_on_tick(Tick{9, false, {}}, planner));
  EXPECT_TRUE(works_on_tick(Tick{0, false, {}}, planner)) << "the start-up handshake is everyone's";
  EXPECT_TRUE(works_on_tick(Tick{9, true, {}}, planner)) << "the closing tick is everyone's";
}

}  // namespace
