#pragma once

#include <fastdds/rtps/common/SerializedPayload.h>

#include <algorithm>
#include <cstdint>
#include <vector>

#include "vil/dds/message_registry.hpp"

namespace vil::dds {

// CDR bytes (as recorded or held back) into a sample of `type`.
inline bool from_cdr(eprosima::fastdds::dds::TopicDataType& type, const std::vector<std::uint8_t>& bytes,
                     void* sample) {
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(bytes.size()));
  std::copy(bytes.begin(), bytes.end(), payload.data);
  payload.length = static_cast<std::uint32_t>(bytes.size());
  return type.deserialize(&payload, sample);
}

// CDR bytes <-> a generated message, through its PubSubType.
template <class T>
bool from_cdr(const std::vector<std::uint8_t>& bytes, T& out) {
  typename msg_reflect::MessageTraits<T>::PubSubType type;
  return from_cdr(type, bytes, &out);
}

template <class T>
std::vector<std::uint8_t> to_cdr(T& sample) {
  typename msg_reflect::MessageTraits<T>::PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&sample)());
  if (!type.serialize(&sample, &payload)) {
    return {};
  }
  return std::vector<std::uint8_t>(payload.data, payload.data + payload.length);
}

}  // namespace vil::dds
