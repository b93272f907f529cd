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
  const std::string j = vil::msg_reflect::to_json(spat).dump();
  EXPECT_NE(j.find("\"source\":\"vil-twin\""), std::string::npos) << j;
  EXPECT_NE(j.find("\"sequence_number\":7"), std::string::npos) << j;
  EXPECT_NE(j.find("\"phase\":\"PHASE_GREEN\""), std::string::npos) << j;
  EXPECT_NE(j.find("\"remaining_s\":12.5"), std::string::npos) << j;
  EXPECT_NE(j.find("\"lane_indices\":[0,1]"), std::string::npos) << j;
  EXPECT_LT(j.find("\"header\""), j.find("\"signals\"")) << "fields in IDL order: " << j;
}

TEST(JsonReflect, NonFiniteNumbersBecomeNullAndStringsAreEscaped) {
  vil::msg::SignalState s;
  s.intersection_id("a\"b\n");
  s.remaining_s(std::numeric_limits<double>::quiet_NaN());
  const std::string j = vil::msg_reflect::to_json(s).dump();
  EXPECT_NE(j.find("\"remaining_s\":null"), std::string::npos) << j;
  EXPECT_NE(j.find("\"intersection_id\":\"a\\\"b\\n\""), std::string::npos) << j;
}

TEST(JsonReflect, RegistryHeaderAccessorReadsTheHeader) {
  const auto* info = vil::dds::find_message_type("vil::msg::ControlCommand");
  ASSERT_NE(info, nullptr);
  vil::msg::ControlCommand c;
  c.header().sequence_number(42);
  EXPECT_EQ(info->header_of(&c).sequence_number(), 42u);
}
