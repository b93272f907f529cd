// Integration: a real-time NodeRuntime (real DDS participant) runs tasks
// registered on a thread of their own beside its main loop, so that a slow
// main-thread task (the twin's SUMO step) cannot hold them back.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <thread>
#include <vector>

#include "health.h"
#include "planner_vehicle_stand_in.hpp"
#include "vil/core/clock.hpp"
#include "vil/dds/participant.hpp"

namespace {

constexpr std::int64_t kMs = 1'000'000;

struct Gaps {
  std::int64_t max_gap_ns = 0;
  int runs = 0;
};

// A real-time planner runtime alone in its run, for 1.5 s.
vil::node::RuntimeOptions alone(int domain) {
  auto options = vil::test::planner_runtime_options(domain, 1.5);
  options.run_processes = {"vil-planner"};
  return options;
}

// A 10 Hz main-thread task that takes 60 ms, beside a 100 Hz task on `thread`.
Gaps run_beside_a_slow_task(int domain, const std::string& thread) {
  auto runtime = vil::node::NodeRuntime::create(alone(domain));
  EXPECT_TRUE(runtime) << runtime.error().message;
  Gaps gaps;
  if (!runtime) return gaps;
  std::int64_t last_ns = -1;
  runtime.value()->add_periodic("slow", 10.0,
                                [](std::int64_t) { std::this_thread::sleep_for(std::chrono::milliseconds(60)); });
  runtime.value()->add_periodic(
      "fast", 100.0,
      [&](std::int64_t now_ns) {
        if (last_ns >= 0) gaps.max_gap_ns = std::max(gaps.max_gap_ns, now_ns - last_ns);
        last_ns = now_ns;
        ++gaps.runs;
      },
      0, thread);
  EXPECT_EQ(runtime.value()->run(), 0);
  return gaps;
}

}  // namespace

TEST(TaskThreads, ATaskOnItsOwnThreadKeepsItsPeriodBesideASlowMainThreadTask) {
  const auto own = run_beside_a_slow_task(76, "plant");
  EXPECT_LT(own.max_gap_ns, 45 * kMs);
  EXPECT_GE(own.runs, 120);
  // The same task on the main thread waits for the slow one: what the thread is for.
  const auto shared = run_beside_a_slow_task(77, "");
  EXPECT_GE(shared.max_gap_ns, 50 * kMs);
}

namespace {

// Where in its period each of the runtime's heartbeats was stamped, measured
// from the start of the run (a 100 Hz task's first period). The runtime does
// not read its own heartbeat: an observer in another participant does.
std::vector<std::int64_t> heartbeat_offsets_ns(int domain, double phase_s) {
  auto options = alone(domain);
  options.heartbeat_rate_hz = 10.0;
  options.heartbeat_phase_s = phase_s;
  auto runtime = vil::node::NodeRuntime::create(options);
  EXPECT_TRUE(runtime) << runtime.error().message;
  if (!runtime) return {};
  const vil::core::SteadyClock clock;
  auto observer = vil::dds::Participant::create({"vil-observer", domain, options.qos_file}, clock);
  EXPECT_TRUE(observer) << observer.error().message;
  if (!observer) return {};
  auto observed = observer.value()->reader<vil::msg::Heartbeat>(vil::dds::topic::kHeartbeat);
  EXPECT_TRUE(observed) << observed.error().message;
  if (!observed) return {};
  for (int i = 0; i < 250 && observed.value().base().matched_writers() < 1; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  std::int64_t start_ns = -1;
  std::vector<std::int64_t> stamps_ns;
  stamps_ns.reserve(64);
  runtime.value()->add_periodic("loop", 100.0, [&](std::int64_t now_ns) {
    if (start_ns < 0) start_ns = now_ns;
  });
  observed.value().on_message([&](const vil::msg::Heartbeat& hb, const vil::dds::SampleMeta&) {
    if (hb.process() == "vil-planner") stamps_ns.push_back(hb.header().source_stamp_ns());
  });
  EXPECT_EQ(runtime.value()->run(), 0);
  observer.value()->drain_readers();
  std::vector<std::int64_t> offsets_ns;
  for (const auto stamp_ns : stamps_ns) offsets_ns.push_back((stamp_ns - start_ns) % (100 * kMs));
  return offsets_ns;
}

}  // namespace

// Real time: the heartbeat is sent heartbeat_phase_s into its period, not at
// the period start, where the control loops publish.
TEST(TaskThreads, TheHeartbeatIsSentItsPhaseIntoItsPeriod) {
  const auto phased = heartbeat_offsets_ns(62, 0.0075);
  ASSERT_GE(phased.size(), 10U);
  for (const auto offset_ns : phased) {
    EXPECT_GE(offset_ns, 7 * kMs + kMs / 2);
    EXPECT_LT(offset_ns, 12 * kMs) << "stamped more than 4.5 ms after it was due";
  }
  const auto at_start = heartbeat_offsets_ns(63, 0.0);
  ASSERT_GE(at_start.size(), 10U);
  for (const auto offset_ns : at_start) EXPECT_LT(offset_ns, 4 * kMs + kMs / 2);
}
