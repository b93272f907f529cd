// Integration: a real-time NodeRuntime (real DDS participant) runs tasks
// registered on a thread of their own beside its main loop, so that a slow
// main-thread task (the twin's SUMO step) cannot hold them back.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <thread>

#include "planner_vehicle_stand_in.hpp"

namespace {

constexpr std::int64_t kMs = 1'000'000;

struct Gaps {
  std::int64_t max_gap_ns = 0;
  int runs = 0;
};

// A 10 Hz main-thread task that takes 60 ms, beside a 100 Hz task on `thread`.
Gaps run_beside_a_slow_task(int domain, const std::string& thread) {
  auto options = vil::test::planner_runtime_options(domain, 1.5);
  options.run_processes = {"vil-planner"};
  auto runtime = vil::node::NodeRuntime::create(options);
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
