#pragma once

// `vil run`'s last line, "run: cpu_s vil-twin=3.38 vil-planner=4.26 wall_s=14.73":
// the CPU seconds of each process of the run and its wall time. Read by
// `vil experiment` and bench_time_split.

#include <cstdlib>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace vil::front {

constexpr const char* kCpuSplitTag = "run: cpu_s ";

// The name=value fields of the last such line in `text` (wall_s among them); none without one.
inline std::vector<std::pair<std::string, double>> parse_cpu_split(const std::string& text) {
  std::vector<std::pair<std::string, double>> fields;
  const auto at = text.rfind(kCpuSplitTag);
  if (at == std::string::npos) return fields;
  const auto from = at + std::string(kCpuSplitTag).size();
  std::istringstream line(text.substr(from, text.find('\n', from) - from));
  std::string field;
  while (line >> field) {
    const auto eq = field.find('=');
    if (eq != std::string::npos) fields.emplace_back(field.substr(0, eq), std::strtod(field.c_str() + eq + 1, nullptr));
  }
  return fields;
}

}  // namespace vil::front
