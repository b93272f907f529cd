#include "vil/dds/topics.hpp"

#include <algorithm>

#include "vil/dds/message_registry.hpp"

namespace vil::dds {

const TopicSpec* find_topic(std::string_view name) {
  for (const auto& spec : kTopics) {
    if (spec.name == name) {
      return &spec;
    }
  }
  return nullptr;
}

bool reads_topic(const TopicSpec& spec, std::string_view process) {
  if (process == process::kRecorder) {
    return true;
  }
  std::string_view rest = spec.readers;
  while (!rest.empty()) {
    const auto comma = rest.find(',');
    if (rest.substr(0, comma) == process) {
      return true;
    }
    rest = comma == std::string_view::npos ? std::string_view{} : rest.substr(comma + 1);
  }
  return false;
}

int writers_in_run(const TopicSpec& spec, const std::vector<std::string>& run_processes, std::string_view left_out) {
  const auto count = [&](std::string_view process) {
    return static_cast<int>(std::count(run_processes.begin(), run_processes.end(), process));
  };
  const auto in_run = [&](std::string_view process) { return process == left_out ? 0 : count(process); };
  if (spec.writer != process::kAnyProcess) return in_run(spec.writer);
  const int all = static_cast<int>(run_processes.size()) - (left_out.empty() ? 0 : count(left_out));
  if (spec.name == topic::kHeartbeat) return all;
  if (spec.name == topic::kClockAck) return all - in_run(process::kTwin);
  return 0;
}

std::string process_partition(std::string_view process) {
  return "vil.process." + std::string(process);
}

const MessageTypeInfo* find_message_type(const std::string& type_name) {
  for (const auto& info : message_types()) {
    if (info.type_name == type_name) {
      return &info;
    }
  }
  return nullptr;
}

}  // namespace vil::dds
