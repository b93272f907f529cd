#pragma once

#include <fastdds/dds/topic/TopicDataType.hpp>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "header.h"

namespace vil::dds {

// What the generic parts (recorder, dump) need to handle a message type by
// name. Filled by the generated registry (idl_reflect.py), one entry per IDL
// struct that starts with `Header header`.
struct MessageTypeInfo {
  std::string type_name;
  std::function<std::unique_ptr<eprosima::fastdds::dds::TopicDataType>()> make_type_support;
  std::function<const msg::Header&(const void* sample)> header_of;
  // The sample's fields in IDL order (vil dump).
  std::function<nlohmann::ordered_json(const void* sample)> to_json;
};

const std::vector<MessageTypeInfo>& message_types();
const MessageTypeInfo* find_message_type(const std::string& type_name);

template <class T>
MessageTypeInfo make_message_type_info();

}  // namespace vil::dds

#include "vil_msg_reflect.hpp"

namespace vil::dds {

template <class T>
MessageTypeInfo make_message_type_info() {
  using Traits = msg_reflect::MessageTraits<T>;
  MessageTypeInfo info;
  info.type_name = std::string(Traits::type_name);
  info.make_type_support = [] { return std::make_unique<typename Traits::PubSubType>(); };
  info.header_of = [](const void* sample) -> const msg::Header& { return static_cast<const T*>(sample)->header(); };
  info.to_json = [](const void* sample) { return msg_reflect::to_json(*static_cast<const T*>(sample)); };
  return info;
}

}  // namespace vil::dds
