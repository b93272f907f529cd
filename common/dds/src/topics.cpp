#include "vil/dds/topics.hpp"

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

const MessageTypeInfo* find_message_type(const std::string& type_name) {
  for (const auto& info : message_types()) {
    if (info.type_name == type_name) {
      return &info;
    }
  }
  return nullptr;
}

}  // namespace vil::dds
