#include "process_helpers.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sched.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <regex>
#include <sstream>
#include <thread>

namespace vil::test {

CommandResult run_command(const std::string& command_line, int timeout_s) {
  CommandResult result;
  const std::string wrapped = "timeout " + std::to_string(timeout_s) + " " + command_line + " 2>&1";
  FILE* pipe = popen(wrapped.c_str(), "r");
  if (pipe == nullptr) {
    return result;
  }
  std::array<char, 4096> buf{};
  while (std::fgets(buf.data(), buf.size(), pipe) != nullptr) {
    result.output += buf.data();
  }
  const int status = pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return result;
}

std::string bin(const std::string& name) {
  return std::string(VIL_BIN_DIR) + "/" + name;
}

std::string temp_file(const std::string& tag, const std::string& extension) {
  return "/tmp/vil_it_" + tag + "_" + std::to_string(getpid()) + extension;
}

void remove_recording(const std::string& path) {
  for (const char* suffix : {"", "-wal", "-shm"}) {
    std::remove((path + suffix).c_str());
  }
}

pid_t spawn(const std::vector<std::string>& argv, const std::string& log_path) {
  const pid_t pid = fork();
  if (pid == 0) {
    const int fd = open(log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fd, 1);
    dup2(fd, 2);
    std::vector<char*> args;
    for (const auto& a : argv) {
      args.push_back(const_cast<char*>(a.c_str()));
    }
    args.push_back(nullptr);
    execv(args[0], args.data());
    _exit(127);
  }
  return pid;
}

int wait_exit(pid_t pid, double timeout_s) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < deadline) {
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid) {
      return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return -1;
}

bool wait_until(const std::function<bool()>& done, double timeout_s) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (!done()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return true;
}

bool wait_for_text(const std::string& path, const std::string& text, double timeout_s) {
  return wait_until([&] { return read_file(path).find(text) != std::string::npos; }, timeout_s);
}

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string write_config(const std::string& tag, const std::string& from, const std::string& pattern,
                         const std::string& replacement) {
  return write_deploy_file(tag, "config/" + from, pattern, replacement);
}

std::string write_deploy_file(const std::string& tag, const std::string& from, const std::string& pattern,
                              const std::string& replacement) {
  const std::string text = read_file(std::string(VIL_DEPLOY_DIR) + "/" + from);
  const std::string changed =
      std::regex_replace(text, std::regex(pattern), replacement, std::regex_constants::format_first_only);
  EXPECT_NE(text, changed) << "pattern did not match: " << pattern;
  const auto path = temp_file(tag, ".yaml");
  std::ofstream(path) << changed;
  return path;
}

bool may_use_sched_fifo() {
  bool ok = false;
  std::thread probe([&ok] {
    sched_param p{};
    p.sched_priority = 1;
    ok = sched_setscheduler(0, SCHED_FIFO, &p) == 0;
  });
  probe.join();
  return ok;
}

std::string write_corridor_1km_scenario(const std::string& name, double route_length_m,
                                        const std::vector<std::string>& intersections) {
  const auto path = temp_file("scenario_" + name, ".yaml");
  std::ofstream out(path);
  out << "name: " << name << "\nnetwork: corridor_1km\ndemand: demand.rou.xml\nadditional: []\n"
      << "sumo_step_s: 0.1\nwarmup_s: 0\nroute_length_m: " << route_length_m << "\n"
      << "ego: {route: ego_route, type: ego, start_s_m: 20, lane: 0, speed_mps: 10}\nintersections:\n";
  for (const auto& intersection : intersections) out << "  - " << intersection << "\n";
  return path;
}

}  // namespace vil::test
