#include <gtest/gtest.h>

#include <limits>

#include "vil/dds/message_registry.hpp"
#include "vil/dds/topics.hpp"

TEST(JsonReflect, EveryTopicTypeIsInTheGeneratedRegistry) {
  for (const auto& spec : vil::dds::kTopics) {
    EXPECT_NE(vil::dds::find_message_type(std::string(spec.type_name)), nullptr) << spec.name;
  }
}

TEST(JsonReflect, MessagePrintsNestedFieldsEnumsAndSequences) {
  vil::msg::Spat spat;
  spat.header().source("vil-twin");
  spat.header().sequence_number(7);
  vil::msg::SignalState s;
  s.intersection_id("I1");
  s.phase(vil::msg::PHASE_GREEN);
  s.remaining_s(12.5);
  s.lane_indices({0, 1});
  spat.signals().push_back(s);
  vil::dds::JsonWriter w;
  vil::msg_reflect::to_json(spat, w);
  const std::string& j = w.str();
  EXPECT_NE(j.find("\"source\":\"vil-twin\""), std::string::npos) << j;
  EXPECT_NE(j.find("\"sequence_number\":7"), std::string::npos) << j;
  EXPECT_NE(j.find("\"phase\":\"PHASE_GREEN\""), std::string::npos) << j;
  EXPECT_NE(j.find("\"remaining_s\":12.5"), std::string::npos) << j;
  EXPECT_NE(j.find("\"lane_indices\":[0,1]"), std::string::npos) << j;
}

TEST(JsonReflect, NonFiniteNumbersBecomeNullAndStringsAreEscaped) {
  vil::dds::JsonWriter w;
  w.begin_object();
  w.key("x");
  w.number(std::numeric_limits<double>::quiet_NaN());
  w.key("s");
  w.string("a\"b\n");
  w.end_object();
  EXPECT_EQ(w.str(), "{\"x\":null,\"s\":\"a\\\"b\\n\"}");
}

TEST(JsonReflect, RegistryHeaderAccessorReadsTheHeader) {
  const auto* info = vil::dds::find_message_type("vil::msg::ControlCommand");
  ASSERT_NE(info, nullptr);
  vil::msg::ControlCommand c;
  c.header().sequence_number(42);
  EXPECT_EQ(info->header_of(&c).sequence_number(), 42u);
}
