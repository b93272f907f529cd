#include "cpu_slots.hpp"

#include <sched.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace vil::front {

std::vector<int> cpus_of_slot(const std::vector<int>& allowed, int slots, int slot) {
  const int n = static_cast<int>(allowed.size());
  if (n == 0 || slots <= 0 || slot < 0 || slot >= slots) return {};
  if (slots >= n) return {allowed[static_cast<std::size_t>(slot % n)]};
  const auto begin = static_cast<std::size_t>(slot * n / slots);
  const auto end = static_cast<std::size_t>((slot + 1) * n / slots);
  return {allowed.begin() + static_cast<std::ptrdiff_t>(begin), allowed.begin() + static_cast<std::ptrdiff_t>(end)};
}

std::optional<std::vector<int>> allowed_cpus(pid_t pid) {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(pid, sizeof set, &set) != 0) return std::nullopt;
  std::vector<int> cpus;
  for (int cpu = 0; cpu < CPU_SETSIZE; ++cpu) {
    if (CPU_ISSET(cpu, &set)) cpus.push_back(cpu);
  }
  return cpus;
}

namespace {

// Every process's parent, from /proc/<pid>/stat ("pid (comm) state ppid ...").
std::vector<std::pair<pid_t, pid_t>> parents() {
  std::vector<std::pair<pid_t, pid_t>> out;
  std::error_code error;
  for (const auto& entry : std::filesystem::directory_iterator("/proc", error)) {
    const std::string name = entry.path().filename();
    if (name.empty() || name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream stat(entry.path() / "stat");
    std::string line;
    if (!std::getline(stat, line)) continue;
    const auto comm_end = line.rfind(')');
    if (comm_end == std::string::npos) continue;
    std::istringstream rest(line.substr(comm_end + 1));
    char state = 0;
    pid_t parent = 0;
    if (rest >> state >> parent) out.emplace_back(static_cast<pid_t>(std::stol(name)), parent);
  }
  return out;
}

cpu_set_t cpu_set_of(const std::vector<int>& cpus) {
  cpu_set_t set;
  CPU_ZERO(&set);
  for (int cpu : cpus) CPU_SET(cpu, &set);
  return set;
}

}  // namespace

int move_tree_affinity(pid_t root, const std::vector<int>& from, const std::vector<int>& to) {
  cpu_set_t held = cpu_set_of(from);
  cpu_set_t set = cpu_set_of(to);
  const auto links = parents();
  std::vector<pid_t> tree = {root};
  for (std::size_t i = 0; i < tree.size(); ++i) {
    for (const auto& [pid, parent] : links) {
      if (parent == tree[i]) tree.push_back(pid);
    }
  }
  int moved = 0;
  for (pid_t pid : tree) {
    std::error_code error;
    for (const auto& task : std::filesystem::directory_iterator("/proc/" + std::to_string(pid) + "/task", error)) {
      const auto tid = static_cast<pid_t>(std::stol(task.path().filename().string()));
      cpu_set_t current;
      if (sched_getaffinity(tid, sizeof current, &current) != 0 || !CPU_EQUAL(&current, &held)) continue;
      if (sched_setaffinity(tid, sizeof set, &set) == 0) ++moved;
    }
  }
  return moved;
}

std::optional<int> free_slot(const std::vector<int>& taken, int slots) {
  for (int slot = 0; slot < slots; ++slot) {
    if (std::find(taken.begin(), taken.end(), slot) == taken.end()) return slot;
  }
  return std::nullopt;
}

}  // namespace vil::front
