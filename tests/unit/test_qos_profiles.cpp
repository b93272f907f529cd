// The QoS file every process loads (deploy/qos/vil_qos.xml): each topic of
// the runtime has a writer and a reader profile, all reliable, no writer
// asks for an acknowledgement with every sample, and the lockstep handshake's
// samples reach a reader that matches their writer late.
#include <fastrtps/attributes/PublisherAttributes.h>
#include <fastrtps/attributes/SubscriberAttributes.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>
#include <gtest/gtest.h>

#include <string>

#include "vil/dds/topics.hpp"

namespace {

namespace xml = eprosima::fastrtps::xmlparser;

class QosProfiles : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    ASSERT_EQ(xml::XMLProfileManager::loadXMLFile(std::string(VIL_DEPLOY_DIR) + "/qos/vil_qos.xml"),
              xml::XMLP_ret::XML_OK);
  }
};

TEST_F(QosProfiles, EveryTopicHasReliableWriterAndReaderProfiles) {
  for (const auto& topic : vil::dds::kTopics) {
    const std::string name(topic.name);
    eprosima::fastrtps::PublisherAttributes writer;
    ASSERT_EQ(xml::XMLProfileManager::fillPublisherAttributes(name, writer, false), xml::XMLP_ret::XML_OK) << name;
    EXPECT_EQ(writer.qos.m_reliability.kind, eprosima::fastdds::dds::RELIABLE_RELIABILITY_QOS) << name;
    eprosima::fastrtps::SubscriberAttributes reader;
    ASSERT_EQ(xml::XMLProfileManager::fillSubscriberAttributes(name, reader, false), xml::XMLP_ret::XML_OK) << name;
    EXPECT_EQ(reader.qos.m_reliability.kind, eprosima::fastdds::dds::RELIABLE_RELIABILITY_QOS) << name;
  }
}

// A heartbeat on every sample makes every reader answer with an ACKNACK:
// twice the messages, and twice the thread wake-ups, of the samples alone.
// Lost samples are still repaired: by the writers' periodic heartbeats.
TEST_F(QosProfiles, NoWriterPiggybacksAHeartbeatOnItsSamples) {
  for (const auto& topic : vil::dds::kTopics) {
    const std::string name(topic.name);
    eprosima::fastrtps::PublisherAttributes writer;
    ASSERT_EQ(xml::XMLProfileManager::fillPublisherAttributes(name, writer, false), xml::XMLP_ret::XML_OK) << name;
    EXPECT_TRUE(writer.qos.disable_heartbeat_piggyback) << name;
  }
}

// Tick 0 and its acks are written once, as soon as the writer has matched its
// readers; a reader can match the writer after that, and DDS promises such a
// sample only to a TRANSIENT_LOCAL reader of a TRANSIENT_LOCAL writer.
TEST_F(QosProfiles, TheHandshakeTopicsReachReadersThatMatchLate) {
  const auto transient_local = eprosima::fastdds::dds::TRANSIENT_LOCAL_DURABILITY_QOS;
  for (const char* topic : {"clock/tick", "clock/ack"}) {
    const std::string name(topic);
    eprosima::fastrtps::PublisherAttributes writer;
    ASSERT_EQ(xml::XMLProfileManager::fillPublisherAttributes(name, writer, false), xml::XMLP_ret::XML_OK) << name;
    EXPECT_EQ(writer.qos.m_durability.kind, transient_local) << name;
    for (const std::string& profile : {name, "recorder/" + name}) {
      eprosima::fastrtps::SubscriberAttributes reader;
      ASSERT_EQ(xml::XMLProfileManager::fillSubscriberAttributes(profile, reader, false), xml::XMLP_ret::XML_OK)
          << profile;
      EXPECT_EQ(reader.qos.m_durability.kind, transient_local) << profile;
    }
  }
}

}  // namespace
