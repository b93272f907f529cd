// The topic table's count of writers per lockstep run, which the start-up
// handshake waits for on every reader.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "vil/dds/security_policy.hpp"
#include "vil/dds/topics.hpp"

namespace {

int writers(std::string_view topic, const std::vector<std::string>& run, std::string_view left_out = {}) {
  const auto* spec = vil::dds::find_topic(topic);
  EXPECT_NE(spec, nullptr) << topic;
  return spec != nullptr ? vil::dds::writers_in_run(*spec, run, left_out) : -1;
}

const std::vector<std::string> kRun = {"vil-twin", "vil-planner", "vil-actuator", "vil-recorder"};

}  // namespace

TEST(TopicTable, EachTopicOfARunHasItsOneWriter) {
  for (const char* topic :
       {"clock/tick", "localization", "world/vehicles", "spat", "map/route", "plan/trajectory", "plan/lane_decision",
        "control/command", "vehicle/state", "energy/measurement", "actuator/status"}) {
    EXPECT_EQ(writers(topic, kRun), 1) << topic;
  }
}

TEST(TopicTable, EveryProcessSendsHeartbeatsAndEveryFollowerAcks) {
  EXPECT_EQ(writers("health/heartbeat", kRun), 4);
  EXPECT_EQ(writers("clock/ack", kRun), 3) << "all but the time master";
  EXPECT_EQ(writers("clock/ack", {"vil-twin", "vil-actuator"}), 1);
}

TEST(TopicTable, WritersFromOutsideTheRunAreNotWaitedFor) {
  EXPECT_EQ(writers("fault/injection", kRun), 0);
  EXPECT_EQ(writers("operator/request", kRun), 0);
  EXPECT_EQ(writers("spat/actual", kRun), 0);
  auto with_ingest = kRun;
  with_ingest.emplace_back("vil-spat-ingest");
  EXPECT_EQ(writers("spat/actual", with_ingest), 1);
  EXPECT_EQ(writers("control/command", {"vil-twin", "vil-actuator"}), 0) << "no planner in this run";
}

// A peer reader's process is left out of the count: it never matches its own writer.
TEST(TopicTable, AProcessLeftOutIsNotCountedAsAWriter) {
  EXPECT_EQ(writers("health/heartbeat", kRun, "vil-planner"), 3);
  EXPECT_EQ(writers("health/heartbeat", kRun, "vil-spat-ingest"), 4) << "not in the run";
  EXPECT_EQ(writers("clock/ack", kRun, "vil-planner"), 2);
  EXPECT_EQ(writers("clock/ack", kRun, "vil-twin"), 3) << "the time master acks nothing";
  EXPECT_EQ(writers("control/command", kRun, "vil-planner"), 0);
  EXPECT_EQ(writers("control/command", kRun, "vil-twin"), 1);
}

namespace {

int occurrences(const std::string& text, const std::string& what) {
  int n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

}  // namespace

TEST(TopicTable, UnderDdsSecurityEveryTopicIsEncryptedAndEveryRtpsMessageSigned) {
  const std::string g = vil::dds::governance_xml();
  EXPECT_EQ(occurrences(g, "<topic_rule>"), 1) << g;
  EXPECT_EQ(occurrences(g, "<topic_expression>*</topic_expression>"), 1) << "one rule, every topic: " << g;
  EXPECT_EQ(occurrences(g, "<data_protection_kind>ENCRYPT</data_protection_kind>"), 1) << g;
  EXPECT_EQ(occurrences(g, "<metadata_protection_kind>ENCRYPT</metadata_protection_kind>"), 1) << g;
  EXPECT_EQ(occurrences(g, "<rtps_protection_kind>SIGN</rtps_protection_kind>"), 1) << g;
  EXPECT_EQ(occurrences(g, "<discovery_protection_kind>ENCRYPT</discovery_protection_kind>"), 1) << g;
}
