#pragma once

#include <sys/types.h>

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace vil::test {

struct CommandResult {
  int exit_code = -1;
  std::string output;  // stdout and stderr together
};

// Runs a shell command line to completion (bounded by `timeout`), capturing its output.
CommandResult run_command(const std::string& command_line, int timeout_s = 240);

std::string bin(const std::string& name);
std::string temp_file(const std::string& tag, const std::string& extension);
void remove_recording(const std::string& path);

// Starts argv[0] (a path) with its output sent to log_path; returns its pid.
pid_t spawn(const std::vector<std::string>& argv, const std::string& log_path);
// Waits up to timeout_s for the child; returns its exit status code, or -1 on timeout.
int wait_exit(pid_t pid, double timeout_s);

std::string read_file(const std::string& path);

// Polls `done` every 20 ms for up to timeout_s; whether it became true.
bool wait_until(const std::function<bool()>& done, double timeout_s);
// Waits up to timeout_s for `text` to appear in the file at `path` (a process's log).
bool wait_for_text(const std::string& path, const std::string& text, double timeout_s);

// Can this process make a thread SCHED_FIFO (root or CAP_SYS_NICE)?
bool may_use_sched_fifo();

// A copy of deploy/<from> with the first match of `pattern` (a regex)
// replaced, in a temporary file; fails the test if the pattern is not there.
std::string write_deploy_file(const std::string& tag, const std::string& from, const std::string& pattern,
                              const std::string& replacement);
// The same for deploy/config/<from>.
std::string write_config(const std::string& tag, const std::string& from, const std::string& pattern,
                         const std::string& replacement);

// A scenario on deploy/scenarios/corridor_1km in a temporary file: the ego
// starts 20 m in at 10 m/s, no warm-up; `intersections` is the YAML list's
// items, one "{id: ..., tls: ..., actual: false}" per line.
std::string write_corridor_1km_scenario(const std::string& name, double route_length_m,
                                        const std::vector<std::string>& intersections);

}  // namespace vil::test
