// How `vil run` watches its processes (watch_run), on real child processes:
// the run ends when they all have, at the first failure, at the wall limit,
// or, in lockstep, once the time master ended and a straggler outlived the
// teardown grace.
#include <gtest/gtest.h>

#include <chrono>

#include "supervisor.hpp"

namespace f = vil::front;

namespace {

// A child named by the program it runs (watch_run names its stragglers so).
f::ChildSpec child(const std::string& program, const std::vector<std::string>& args) {
  return {program, args, "", "", {}, {}};
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

const auto never = [] { return false; };

}  // namespace

TEST(WatchRun, EndsWhenEveryChildHasEnded) {
  f::Supervisor sup("/bin");
  ASSERT_TRUE(sup.start(child("/bin/sleep", {"0.1"})));
  ASSERT_TRUE(sup.start(child("/usr/bin/sleep", {"0.3"})));
  const auto end = f::watch_run(sup, {}, never);
  EXPECT_FALSE(end.failed);
  EXPECT_TRUE(end.stuck_in_teardown.empty());
  EXPECT_TRUE(sup.all_exited());
}

TEST(WatchRun, AChildThatFailsEndsItAsFailed) {
  f::Supervisor sup("/bin");
  ASSERT_TRUE(sup.start(child("/bin/sh", {"-c", "exit 3"})));
  ASSERT_TRUE(sup.start(child("/bin/sleep", {"30"})));
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_TRUE(f::watch_run(sup, {}, never).failed);
  EXPECT_LT(seconds_since(t0), 5.0);
  sup.stop_all(1.0);
}

TEST(WatchRun, AStragglerAfterTheTimeMasterEndedIsGivenUpOnAfterTheGrace) {
  f::Supervisor sup("/bin");
  ASSERT_TRUE(sup.start(child("/bin/sleep", {"0.1"})));          // the time master
  ASSERT_TRUE(sup.start(child("/usr/bin/sleep", {"0.2"})));      // tears down in time
  ASSERT_TRUE(sup.start(child("/bin/sh", {"-c", "exec sleep 30"})));  // hangs
  f::RunWatch watch;
  watch.first_ends_run = true;
  watch.teardown_grace_s = 0.5;
  const auto t0 = std::chrono::steady_clock::now();
  const auto end = f::watch_run(sup, watch, never);
  EXPECT_FALSE(end.failed);
  EXPECT_LT(seconds_since(t0), 5.0);
  EXPECT_GE(seconds_since(t0), 0.6);
  EXPECT_EQ(end.stuck_in_teardown, (std::set<std::string>{"/bin/sh"}));
  EXPECT_TRUE(sup.children()[1].exited) << "the child that tore down in time was not given up on";
  sup.stop_all(1.0);
  EXPECT_TRUE(sup.all_exited());
}

TEST(WatchRun, WithoutATimeMasterNobodyIsGivenUpOnUntilTheWallLimit) {
  f::Supervisor sup("/bin");
  ASSERT_TRUE(sup.start(child("/bin/sleep", {"0.1"})));
  ASSERT_TRUE(sup.start(child("/bin/sh", {"-c", "exec sleep 30"})));
  f::RunWatch watch;
  watch.teardown_grace_s = 0.2;
  watch.wall_limit_s = 1.0;
  const auto t0 = std::chrono::steady_clock::now();
  const auto end = f::watch_run(sup, watch, never);
  EXPECT_GE(seconds_since(t0), 1.0);
  EXPECT_TRUE(end.stuck_in_teardown.empty());
  sup.stop_all(1.0);
}
