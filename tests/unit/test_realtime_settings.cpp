// Real-time settings: read from runtime.realtime, applied to this thread;
// a setting the process may not apply becomes a warning naming it.
#include <gtest/gtest.h>
#include <sched.h>

#include <thread>

#include "vil/node/realtime.hpp"

using vil::node::RealtimeSettings;

TEST(RealtimeSettings, AbsentSectionChangesNothing) {
  auto r = vil::config::ConfigReader::from_string("qos_file: x\n", "test");
  const auto s = vil::node::read_realtime_section(r);
  EXPECT_EQ(s.scheduler, RealtimeSettings::Scheduler::kOther);
  EXPECT_TRUE(s.cpus.empty());
  EXPECT_FALSE(s.lock_memory);
  EXPECT_TRUE(vil::node::apply_realtime_settings(s).empty());
}

TEST(RealtimeSettings, BadValuesAreRefusedNamingTheKey) {
  auto r = vil::config::ConfigReader::from_string(
      "realtime: {scheduler: deadline, priority: 120, cpus: [0], lock_memory: false}\n", "test");
  (void)vil::node::read_realtime_section(r);
  const auto ok = r.finish();
  ASSERT_FALSE(ok.ok());
  EXPECT_NE(ok.error().message.find("realtime.scheduler"), std::string::npos) << ok.error().message;
  EXPECT_NE(ok.error().message.find("realtime.priority"), std::string::npos) << ok.error().message;
}

TEST(RealtimeSettings, AffinityPinsTheCallingThread) {
  auto r = vil::config::ConfigReader::from_string(
      "realtime: {scheduler: other, priority: 0, cpus: [0], lock_memory: false}\n", "test");
  const auto s = vil::node::read_realtime_section(r);
  ASSERT_TRUE(r.finish().ok());
  EXPECT_TRUE(vil::node::apply_realtime_settings(s).empty());
  cpu_set_t set;
  CPU_ZERO(&set);
  ASSERT_EQ(sched_getaffinity(0, sizeof set, &set), 0);
  EXPECT_EQ(CPU_COUNT(&set), 1);
  EXPECT_TRUE(CPU_ISSET(0, &set));
}

TEST(RealtimeSettings, ACpuThisHostLacksIsAWarningNotAFailure) {
  RealtimeSettings s;
  s.cpus = {4095};
  const auto warnings = vil::node::apply_realtime_settings(s);
  ASSERT_EQ(warnings.size(), 1U);
  EXPECT_NE(warnings[0].find("realtime.cpus: CPU 4095"), std::string::npos) << warnings[0];
}

// With the privilege (root or CAP_SYS_NICE) the thread runs SCHED_FIFO;
// without it, the one warning names the setting.
TEST(RealtimeSettings, FifoIsAppliedOrNamedInAWarning) {
  RealtimeSettings s;
  s.scheduler = RealtimeSettings::Scheduler::kFifo;
  s.priority = 10;
  const auto warnings = vil::node::apply_realtime_settings(s);
  if (warnings.empty()) {
    EXPECT_EQ(sched_getscheduler(0), SCHED_FIFO);
    RealtimeSettings back;  // leave the test thread as it was
    EXPECT_TRUE(vil::node::apply_realtime_settings(back).empty());
    EXPECT_EQ(sched_getscheduler(0), SCHED_OTHER);
  } else {
    ASSERT_EQ(warnings.size(), 1U);
    EXPECT_NE(warnings[0].find("realtime.scheduler: SCHED_FIFO"), std::string::npos) << warnings[0];
    EXPECT_NE(sched_getscheduler(0), SCHED_FIFO);
  }
  s.priority = 0;  // FIFO without a priority is refused before the kernel is asked
  const auto refused = vil::node::apply_realtime_settings(s);
  ASSERT_EQ(refused.size(), 1U);
  EXPECT_NE(refused[0].find("realtime.priority"), std::string::npos);
}

TEST(RealtimeSettings, OneBelowStepsRealTimeClassesDownAndNeverBelowOne) {
  using vil::node::one_below;
  EXPECT_EQ(one_below({SCHED_FIFO, 80}).priority, 79);
  EXPECT_EQ(one_below({SCHED_RR, 2}).priority, 1);
  EXPECT_EQ(one_below({SCHED_FIFO, 1}).priority, 1);
  EXPECT_EQ(one_below({SCHED_OTHER, 0}).priority, 0);
  EXPECT_EQ(one_below({SCHED_RR, 5}).policy, SCHED_RR);
}

// The work runs one priority below and the thread returns to its own after;
// under SCHED_OTHER (without the privilege) it just runs the work.
TEST(RealtimeSettings, WorkRunsOnePriorityBelowAndTheThreadReturnsToItsOwn) {
  std::thread([] {
    RealtimeSettings s;
    s.set_fifo(10);
    const bool fifo = vil::node::apply_realtime_settings(s).empty();
    const int own = fifo ? 10 : 0;
    int during = -1;
    EXPECT_TRUE(vil::node::run_one_priority_below([&] { during = vil::node::thread_priority().priority; }));
    EXPECT_EQ(during, fifo ? 9 : 0);
    EXPECT_EQ(vil::node::thread_priority().priority, own);
    EXPECT_EQ(vil::node::thread_priority().policy, fifo ? SCHED_FIFO : SCHED_OTHER);
  }).join();
}
