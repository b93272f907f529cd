// Integration: `--sched-fifo` reaches every thread of a process, Fast DDS's
// receive and event threads included, except the planner's solve worker,
// which does no real-time work, and the twin's SUMO step, which runs one
// priority below. Without the privilege, the process warns naming the
// setting and runs on the default scheduler.
#include <gtest/gtest.h>
#include <sched.h>
#include <signal.h>

#include <chrono>
#include <filesystem>
#include <map>
#include <thread>

#include "process_helpers.hpp"

namespace {

struct ThreadScheduling {
  int policy;
  int priority;
};

// Calls fn(tid, name) for every thread of the process.
template <typename Fn>
void for_each_thread(pid_t pid, Fn fn) {
  for (const auto& entry : std::filesystem::directory_iterator("/proc/" + std::to_string(pid) + "/task")) {
    std::string name = vil::test::read_file(entry.path().string() + "/comm");
    if (!name.empty() && name.back() == '\n') name.pop_back();
    fn(static_cast<pid_t>(std::stoi(entry.path().filename().string())), name);
  }
}

// Thread name -> scheduling of the threads with that name.
std::multimap<std::string, ThreadScheduling> thread_scheduling(pid_t pid) {
  std::multimap<std::string, ThreadScheduling> out;
  for_each_thread(pid, [&](pid_t tid, const std::string& name) {
    sched_param p{};
    (void)sched_getparam(tid, &p);
    out.emplace(name, ThreadScheduling{sched_getscheduler(tid), p.sched_priority});
  });
  return out;
}

std::vector<pid_t> thread_ids(pid_t pid, const std::string& name) {
  std::vector<pid_t> out;
  for_each_thread(pid, [&](pid_t tid, const std::string& comm) {
    if (comm == name) out.push_back(tid);
  });
  return out;
}

// Starts `args` and waits until the process runs its loops and has every
// thread of `threads` (named; the task threads start after the log line); its pid.
pid_t start_and_wait_until_running(const std::vector<std::string>& args, const std::string& log,
                                   const std::vector<std::string>& threads) {
  const pid_t pid = vil::test::spawn(args, log);
  if (pid <= 0) return pid;
  const auto running = [&] {
    if (vil::test::read_file(log).find("running in realtime mode") == std::string::npos) return false;
    return std::all_of(threads.begin(), threads.end(),
                       [&](const std::string& t) { return !thread_ids(pid, t).empty(); });
  };
  EXPECT_TRUE(vil::test::wait_until(running, 15.0)) << vil::test::read_file(log);
  return pid;
}

// Starts `args`, waits until the process runs its loops, and returns the scheduling of its threads.
std::multimap<std::string, ThreadScheduling> scheduling_while_running(const std::vector<std::string>& args,
                                                                      const std::string& log,
                                                                      const std::vector<std::string>& threads) {
  const pid_t pid = start_and_wait_until_running(args, log, threads);
  EXPECT_GT(pid, 0);
  if (pid <= 0) return {};
  auto scheduling = thread_scheduling(pid);
  kill(pid, SIGTERM);
  EXPECT_GE(vil::test::wait_exit(pid, 10.0), 0);
  return scheduling;
}

}  // namespace

TEST(RealtimeThreads, SchedFifoReachesTheDdsThreadsAndSparesThePlanWorker) {
  const auto log = vil::test::temp_file("rt_threads", ".log");
  const auto threads = scheduling_while_running(
      {vil::test::bin("vil-planner"), "--mode", "realtime", "--domain", "91", "--duration-s", "6", "--sched-fifo", "5"},
      log, {"plan-worker"});
  const std::string output = vil::test::read_file(log);
  ASSERT_EQ(threads.count("plan-worker"), 1U) << output;
  ASSERT_GE(threads.size(), 4U) << "the node's thread, the worker and Fast DDS's threads";
  EXPECT_EQ(threads.find("plan-worker")->second.policy, SCHED_OTHER);
  const bool permitted = vil::test::may_use_sched_fifo();
  for (const auto& [name, s] : threads) {
    if (name == "plan-worker") continue;
    EXPECT_EQ(s.policy, permitted ? SCHED_FIFO : SCHED_OTHER) << "thread " << name;
  }
  if (!permitted) {
    EXPECT_NE(output.find("realtime.scheduler: SCHED_FIFO priority 5"), std::string::npos) << output;
  }
}

// The SUMO step runs one priority below the twin's; the rest of the world
// thread's period (the outputs it publishes) and every other thread at it.
TEST(RealtimeThreads, TheTwinsSumoStepAloneRunsOnePriorityBelow) {
  const auto log = vil::test::temp_file("rt_twin_threads", ".log");
  const pid_t pid = start_and_wait_until_running(
      {vil::test::bin("vil-twin"), "--mode", "realtime", "--domain", "90", "--peers", "vil-twin", "--scenario",
       std::string(VIL_DEPLOY_DIR) + "/scenarios/short.yaml", "--duration-s", "20", "--sched-fifo", "5"},
      log, {"world", "vehicle"});
  ASSERT_GT(pid, 0);
  const auto threads = thread_scheduling(pid);
  const auto world = thread_ids(pid, "world");
  std::map<int, int> world_priorities;  // priority -> samples
  for (int i = 0; i < 4000 && world.size() == 1; ++i) {
    sched_param p{};
    if (sched_getparam(world[0], &p) == 0) ++world_priorities[p.sched_priority];
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  kill(pid, SIGTERM);
  EXPECT_GE(vil::test::wait_exit(pid, 10.0), 0);
  const std::string output = vil::test::read_file(log);
  ASSERT_EQ(world.size(), 1U) << output;
  ASSERT_EQ(threads.count("vehicle"), 1U) << output;
  const bool permitted = vil::test::may_use_sched_fifo();
  for (const auto& [name, s] : threads) {
    EXPECT_EQ(s.policy, permitted ? SCHED_FIFO : SCHED_OTHER) << "thread " << name;
    if (name != "world") {
      EXPECT_EQ(s.priority, permitted ? 5 : 0) << "thread " << name;
    }
  }
  // 4 s of 1 ms samples: dozens fall inside the forty SUMO steps, most between them.
  if (permitted) {
    EXPECT_EQ(world_priorities.size(), 2U);
    EXPECT_GT(world_priorities[4], 0) << "never seen in a SUMO step";
    EXPECT_GT(world_priorities[5], world_priorities[4]) << "the step's outputs run at the twin's priority";
  } else {
    EXPECT_EQ(world_priorities.size(), 1U);
    EXPECT_GT(world_priorities[0], 0);
  }
}

TEST(RealtimeThreads, SchedFifoOutOfRangeIsRefusedNamingTheOption) {
  const auto r =
      vil::test::run_command(vil::test::bin("vil-actuator") + " --mode realtime --duration-s 1 --sched-fifo 120");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("--sched-fifo"), std::string::npos) << r.output;
}
