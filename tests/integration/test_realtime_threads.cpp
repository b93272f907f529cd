// Integration: `--sched-fifo` reaches every thread of a process, Fast DDS's
// receive and event threads included, except the planner's solve worker,
// which does no real-time work. Without the privilege, the process warns
// naming the setting and runs on the default scheduler.
#include <gtest/gtest.h>
#include <sched.h>
#include <signal.h>

#include <chrono>
#include <filesystem>
#include <map>
#include <thread>

#include "process_helpers.hpp"

namespace {

// Thread name -> scheduling policies of the threads with that name.
std::multimap<std::string, int> thread_policies(pid_t pid) {
  std::multimap<std::string, int> out;
  for (const auto& entry : std::filesystem::directory_iterator("/proc/" + std::to_string(pid) + "/task")) {
    const pid_t tid = std::stoi(entry.path().filename().string());
    std::string name = vil::test::read_file(entry.path().string() + "/comm");
    if (!name.empty() && name.back() == '\n') name.pop_back();
    out.emplace(name, sched_getscheduler(tid));
  }
  return out;
}

}  // namespace

TEST(RealtimeThreads, SchedFifoReachesTheDdsThreadsAndSparesThePlanWorker) {
  const auto log = vil::test::temp_file("rt_threads", ".log");
  const pid_t pid = vil::test::spawn(
      {vil::test::bin("vil-planner"), "--mode", "realtime", "--domain", "91", "--duration-s", "6", "--sched-fifo", "5"},
      log);
  ASSERT_GT(pid, 0);
  // The participant, its threads and the worker exist once the process logs that it runs.
  std::multimap<std::string, int> policies;
  for (int i = 0; i < 100 && vil::test::read_file(log).find("running in realtime mode") == std::string::npos; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  policies = thread_policies(pid);
  kill(pid, SIGTERM);
  EXPECT_GE(vil::test::wait_exit(pid, 10.0), 0);
  const std::string output = vil::test::read_file(log);
  ASSERT_EQ(policies.count("plan-worker"), 1U) << output;
  ASSERT_GE(policies.size(), 4U) << "the node's thread, the worker and Fast DDS's threads";
  EXPECT_EQ(policies.find("plan-worker")->second, SCHED_OTHER);
  const bool permitted = vil::test::may_use_sched_fifo();
  for (const auto& [name, policy] : policies) {
    if (name == "plan-worker") continue;
    EXPECT_EQ(policy, permitted ? SCHED_FIFO : SCHED_OTHER) << "thread " << name;
  }
  if (!permitted) {
    EXPECT_NE(output.find("realtime.scheduler: SCHED_FIFO priority 5"), std::string::npos) << output;
  }
}

TEST(RealtimeThreads, SchedFifoOutOfRangeIsRefusedNamingTheOption) {
  const auto r =
      vil::test::run_command(vil::test::bin("vil-actuator") + " --mode realtime --duration-s 1 --sched-fifo 120");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("--sched-fifo"), std::string::npos) << r.output;
}
