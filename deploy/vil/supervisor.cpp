#include "supervisor.hpp"

#include <fcntl.h>
#include <sched.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <optional>
#include <thread>

#include "vil/log/log.hpp"

namespace vil::front {

std::string executable_dir() {
  char buf[4096];
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) {
    return ".";
  }
  buf[n] = '\0';
  std::string path(buf);
  return path.substr(0, path.find_last_of('/'));
}

Supervisor::~Supervisor() {
  stop_all(2.0);
}

bool Supervisor::start(const ChildSpec& spec) {
  std::string path = spec.name.front() == '/' ? spec.name : bin_dir_ + "/" + spec.name;
  std::vector<std::string> netns_prefix;
  if (!spec.netns.empty()) {
    netns_prefix = {"netns", "exec", spec.netns, path};
    path = "/usr/sbin/ip";
  }
  std::vector<char*> argv;
  argv.push_back(const_cast<char*>(path.c_str()));
  for (const auto& a : netns_prefix) {
    argv.push_back(const_cast<char*>(a.c_str()));
  }
  for (const auto& a : spec.args) {
    argv.push_back(const_cast<char*>(a.c_str()));
  }
  argv.push_back(nullptr);
  // Built before fork: the child only execs.
  std::vector<char*> envp;
  for (char** e = environ; *e != nullptr; ++e) envp.push_back(*e);
  for (const auto& e : spec.env) envp.push_back(const_cast<char*>(e.c_str()));
  envp.push_back(nullptr);
  cpu_set_t cpus;
  CPU_ZERO(&cpus);
  for (int cpu : spec.cpus) CPU_SET(cpu, &cpus);
  const pid_t pid = fork();
  if (pid < 0) {
    return false;
  }
  if (pid == 0) {
    if (!spec.log_path.empty()) {
      const int fd = ::open(spec.log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
      if (fd >= 0) {
        dup2(fd, STDOUT_FILENO);
        dup2(fd, STDERR_FILENO);
      }
    }
    if (!spec.cpus.empty() && sched_setaffinity(0, sizeof cpus, &cpus) != 0) {
      std::fprintf(stderr, "vil: cannot hold %s to its CPUs (running on any): %s\n", path.c_str(),
                   std::strerror(errno));
    }
    execve(path.c_str(), argv.data(), envp.data());
    std::fprintf(stderr, "vil: cannot execute %s: %s\n", path.c_str(), std::strerror(errno));
    _exit(127);
  }
  Child child;
  child.spec = spec;
  child.pid = pid;
  children_.push_back(std::move(child));
  return true;
}

bool Supervisor::poll() {
  bool changed = false;
  for (auto& c : children_) {
    if (c.exited) {
      continue;
    }
    int status = 0;
    rusage usage{};
    if (wait4(c.pid, &status, WNOHANG, &usage) == c.pid) {
      c.exited = true;
      changed = true;
      c.cpu_s = static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
                1e-6 * static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
      if (WIFEXITED(status)) {
        c.exit_code = WEXITSTATUS(status);
        c.how = "exit " + std::to_string(c.exit_code);
      } else {
        c.exit_code = 128 + WTERMSIG(status);
        c.how = "killed by signal " + std::to_string(WTERMSIG(status));
      }
    }
  }
  return changed;
}

bool Supervisor::all_exited() const {
  for (const auto& c : children_) {
    if (!c.exited) {
      return false;
    }
  }
  return true;
}

bool Supervisor::any_failed() const {
  for (const auto& c : children_) {
    if (c.exited && c.exit_code != 0) {
      return true;
    }
  }
  return false;
}

RunEnd watch_run(Supervisor& sup, const RunWatch& watch, const std::function<bool()>& stop) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  const auto elapsed_s = [&] { return std::chrono::duration<double>(Clock::now() - start).count(); };
  std::optional<double> run_ended_s;
  RunEnd end;
  while (!stop()) {
    std::this_thread::sleep_for(std::chrono::duration<double>(watch.poll_s));
    sup.poll();
    if (sup.any_failed()) {
      end.failed = true;
      break;
    }
    if (sup.all_exited() || (watch.wall_limit_s >= 0.0 && elapsed_s() >= watch.wall_limit_s)) break;
    if (!run_ended_s && watch.first_ends_run && sup.children().front().exited) run_ended_s = elapsed_s();
    if (run_ended_s && elapsed_s() - *run_ended_s > watch.teardown_grace_s) {
      for (const auto& c : sup.children()) {
        if (!c.exited) end.stuck_in_teardown.insert(c.spec.name);
      }
      break;
    }
  }
  return end;
}

void Supervisor::stop_all(double grace_s) {
  for (const auto& c : children_) {
    if (!c.exited) {
      kill(c.pid, SIGTERM);
    }
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(grace_s);
  while (!all_exited() && std::chrono::steady_clock::now() < deadline) {
    poll();
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  for (auto& c : children_) {
    if (!c.exited) {
      kill(c.pid, SIGKILL);
    }
  }
  wait_all();
}

void Supervisor::wait_all() {
  while (!all_exited()) {
    poll();
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

bool configurations_valid(const std::vector<ChildSpec>& specs, const std::string& who) {
  Supervisor sup(executable_dir());
  for (auto spec : specs) {
    spec.args.insert(spec.args.end(), {"--check-config", "--log-level", "warn"});
    spec.log_path.clear();
    if (!sup.start(spec)) {
      spdlog::error("{}: cannot start {}", who, spec.name);
      sup.stop_all(1.0);
      return false;
    }
  }
  sup.wait_all();
  bool valid = true;
  for (const auto& c : sup.children()) {
    if (c.exit_code == 0) continue;
    spdlog::error("{}: {} refused its configuration ({}); nothing was started", who, c.spec.name, c.how);
    valid = false;
  }
  return valid;
}

}  // namespace vil::front
