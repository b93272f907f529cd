#pragma once

#include <sys/types.h>

#include <functional>
#include <set>
#include <string>
#include <vector>

namespace vil::front {

struct ChildSpec {
  std::string name;  // process name, e.g. vil-planner (in the supervisor's bin_dir), or an absolute path
  std::vector<std::string> args;
  std::string log_path;          // stdout and stderr go here when set (else to ours)
  std::string netns;             // run inside this network namespace (`ip netns exec`) when set
  std::vector<std::string> env;  // "NAME=value" entries added to the inherited environment
  std::vector<int> cpus;         // when set, the child and every process it starts run on these CPUs only
};

struct Child {
  ChildSpec spec;
  pid_t pid = -1;
  bool exited = false;
  int exit_code = 0;
  std::string how;     // "exit 0", "signal 9", ...
  double cpu_s = 0.0;  // user + system CPU time, once exited (with its own children)
};

// Starts and watches the processes of a run. Only launching and supervision
// live here; what each process does is in its own folder.
class Supervisor {
 public:
  explicit Supervisor(std::string bin_dir) : bin_dir_(std::move(bin_dir)) {}
  ~Supervisor();

  bool start(const ChildSpec& spec);
  // Reaps children that exited; returns true when one exited since the last call.
  bool poll();
  bool all_exited() const;
  bool any_failed() const;
  // Reaps until every child has exited.
  void wait_all();
  // SIGTERM to every live child, then SIGKILL after grace_s.
  void stop_all(double grace_s);
  const std::vector<Child>& children() const { return children_; }

 private:
  std::string bin_dir_;
  std::vector<Child> children_;
};

// How a run's processes are watched until it ends.
struct RunWatch {
  double wall_limit_s = -1.0;  // realtime: the run ends after this long; negative: when its processes end
  // Lockstep: the first child, the time master, ends the run; the others
  // then only tear down. Fast DDS 2.9.1 can deadlock there, deleting a
  // reader while its event thread removes a writer proxy (both waiting in
  // ResourceEvent::unregister_timer; seen once in 40 runs on a loaded
  // machine, SIGTERM no longer heard). A child still alive this long after
  // the first ended cleanly is given up on: the run, whose samples were all
  // recorded by then, stands.
  bool first_ends_run = false;
  double teardown_grace_s = 20.0;
  double poll_s = 0.02;
};
struct RunEnd {
  bool failed = false;                      // a child exited with an error
  std::set<std::string> stuck_in_teardown;  // children still alive teardown_grace_s after the run ended
};
// Polls the children until every one has exited, one failed, the wall limit
// passed, the run ended and the grace ran out, or `stop` says so.
RunEnd watch_run(Supervisor& sup, const RunWatch& watch, const std::function<bool()>& stop);

// Every process of `specs` checks its configuration (--check-config: its
// YAML, the scenario, the QoS profiles, the DDS Security files), all at once
// and before any of them starts, its output on ours; false when one refused,
// each refusal logged as `who`'s.
bool configurations_valid(const std::vector<ChildSpec>& specs, const std::string& who);

// Directory of the running executable (where the other binaries are).
std::string executable_dir();

}  // namespace vil::front
