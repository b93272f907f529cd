#pragma once

// Real-time settings of a process's control thread, from the optional
// `runtime.realtime` section of its YAML file: scheduling class and
// priority, CPU affinity, memory locking. Without the privileges for one,
// the process warns, naming the setting, and runs without it.

#include <string>
#include <vector>

#include "vil/config/config_reader.hpp"

namespace vil::node {

struct RealtimeSettings {
  enum class Scheduler { kOther, kFifo, kRoundRobin };
  Scheduler scheduler = Scheduler::kOther;
  int priority = 0;       // 1..99 for fifo and rr
  std::vector<int> cpus;  // the thread's CPUs; empty: any
  bool lock_memory = false;
  // --sched-fifo: SCHED_FIFO at `fifo_priority`, the rest unchanged.
  void set_fifo(int fifo_priority) {
    scheduler = Scheduler::kFifo;
    priority = fifo_priority;
  }
};

// runtime.realtime: {scheduler: other|fifo|rr, priority: 0..99, cpus: [..], lock_memory: bool}.
// Absent: no change. Problems are recorded by the reader.
RealtimeSettings read_realtime_section(config::ConfigReader& runtime);

// Applies them to the calling thread (affinity, scheduler) and the process
// (memory lock); returns one warning per setting that could not be applied.
// Threads started afterwards inherit the affinity and scheduler: applied
// before the DDS participant exists, they reach Fast DDS's receive threads.
std::vector<std::string> apply_realtime_settings(const RealtimeSettings& settings);

// The calling thread's scheduler and priority, as "SCHED_FIFO priority 80".
std::string scheduler_in_effect();

// Moves the calling thread back to SCHED_OTHER, for a thread of a real-time
// process that does no real-time work (the planner's 1 Hz solves). Lowering
// needs no privilege; false only if the kernel refused.
bool leave_realtime_scheduling();

// The calling thread's scheduling class (SCHED_*) and priority.
struct ThreadPriority {
  int policy = 0;
  int priority = 0;
};
ThreadPriority thread_priority();
// Sets the calling thread's; false if the kernel refused (raising needs
// RLIMIT_RTPRIO or CAP_SYS_NICE).
bool set_thread_priority(const ThreadPriority& priority);
// Under SCHED_FIFO or SCHED_RR, `from` one priority lower (not below 1);
// under SCHED_OTHER, `from` itself.
ThreadPriority one_below(const ThreadPriority& from);

// Runs `work` on the calling thread one priority below its own, then puts the
// thread back: a long computation (a SUMO step) yields to the threads at the
// process's priority, and what follows it (its outputs) runs at that priority
// again. False if the kernel refused either change; `work` runs regardless.
template <typename Work>
bool run_one_priority_below(Work&& work) {
  const ThreadPriority own = thread_priority();
  const ThreadPriority below = one_below(own);
  const bool changes = below.priority != own.priority;
  const bool stepped = !changes || set_thread_priority(below);
  work();
  return (!changes || set_thread_priority(own)) && stepped;
}

}  // namespace vil::node
