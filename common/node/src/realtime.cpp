#include "vil/node/realtime.hpp"

#include <sched.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace vil::node {

RealtimeSettings read_realtime_section(config::ConfigReader& runtime) {
  RealtimeSettings s;
  auto rt = runtime.optional_section("realtime");
  if (!rt) {
    return s;
  }
  const auto scheduler = rt->choice("scheduler", {"other", "fifo", "rr"});
  s.scheduler = scheduler == "fifo" ? RealtimeSettings::Scheduler::kFifo
                : scheduler == "rr" ? RealtimeSettings::Scheduler::kRoundRobin
                                    : RealtimeSettings::Scheduler::kOther;
  s.priority = static_cast<int>(rt->integer("priority", 0, 99));
  for (auto cpu : rt->integer_list("cpus", 0, CPU_SETSIZE - 1)) {  // against this host's CPUs: when applied
    s.cpus.push_back(static_cast<int>(cpu));
  }
  s.lock_memory = rt->flag("lock_memory");
  return s;
}

namespace {

std::string why() {
  return errno == EPERM ? "not permitted (needs CAP_SYS_NICE / CAP_IPC_LOCK or an rlimit)" : std::strerror(errno);
}

void apply_affinity(const std::vector<int>& cpus, std::vector<std::string>& warnings) {
  if (cpus.empty()) {
    return;
  }
  cpu_set_t set;
  CPU_ZERO(&set);
  const long online = sysconf(_SC_NPROCESSORS_ONLN);
  for (int cpu : cpus) {
    if (cpu < 0 || cpu >= online) {
      warnings.push_back("realtime.cpus: CPU " + std::to_string(cpu) + " is not one of this host's 0.." +
                         std::to_string(online - 1) + "; affinity left as it was");
      return;
    }
    CPU_SET(cpu, &set);
  }
  if (sched_setaffinity(0, sizeof set, &set) != 0) {
    warnings.push_back("realtime.cpus: " + why() + "; affinity left as it was");
  }
}

void apply_scheduler(const RealtimeSettings& s, std::vector<std::string>& warnings) {
  using S = RealtimeSettings::Scheduler;
  const int policy = s.scheduler == S::kFifo ? SCHED_FIFO : s.scheduler == S::kRoundRobin ? SCHED_RR : SCHED_OTHER;
  const char* name = s.scheduler == S::kFifo         ? "SCHED_FIFO"
                     : s.scheduler == S::kRoundRobin ? "SCHED_RR"
                                                     : "SCHED_OTHER";
  if (policy != SCHED_OTHER && (s.priority < 1 || s.priority > 99)) {
    warnings.push_back(std::string("realtime.priority: ") + name + " needs 1..99, got " + std::to_string(s.priority));
    return;
  }
  sched_param p{};
  p.sched_priority = policy == SCHED_OTHER ? 0 : s.priority;
  if (sched_setscheduler(0, policy, &p) != 0) {
    warnings.push_back(std::string("realtime.scheduler: ") + name + " priority " + std::to_string(s.priority) + ": " +
                       why() + "; running with the default scheduler");
  }
}

}  // namespace

std::vector<std::string> apply_realtime_settings(const RealtimeSettings& s) {
  std::vector<std::string> warnings;
  apply_affinity(s.cpus, warnings);
  apply_scheduler(s, warnings);
  if (s.lock_memory && mlockall(MCL_CURRENT | MCL_FUTURE) != 0) {
    warnings.push_back("realtime.lock_memory: " + why() + "; memory may be paged out");
  }
  return warnings;
}

std::string scheduler_in_effect() {
  const ThreadPriority t = thread_priority();
  const char* name = t.policy == SCHED_FIFO ? "SCHED_FIFO" : t.policy == SCHED_RR ? "SCHED_RR" : "SCHED_OTHER";
  return std::string(name) + " priority " + std::to_string(t.priority);
}

bool leave_realtime_scheduling() {
  return thread_priority().policy == SCHED_OTHER || set_thread_priority({SCHED_OTHER, 0});
}

ThreadPriority thread_priority() {
  sched_param p{};
  (void)sched_getparam(0, &p);
  return {sched_getscheduler(0), p.sched_priority};
}

bool set_thread_priority(const ThreadPriority& priority) {
  sched_param p{};
  p.sched_priority = priority.priority;
  return sched_setscheduler(0, priority.policy, &p) == 0;
}

ThreadPriority one_below(const ThreadPriority& from) {
  const bool realtime = from.policy == SCHED_FIFO || from.policy == SCHED_RR;
  return {from.policy, realtime && from.priority > 1 ? from.priority - 1 : from.priority};
}

}  // namespace vil::node
