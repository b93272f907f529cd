// Real Fast DDS in one process, two participants: a reader's latency
// histogram holds the samples other processes wrote from its process's run
// start on, not those its own participant wrote (which reach it without the
// network) nor those stamped before the run (which waited for its
// start-up), and it counts all of them. Its latency splits at Fast DDS's
// reception stamp into the transport's part and the wait for the take.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "health.h"
#include "process_helpers.hpp"
#include "vil/core/clock.hpp"
#include "vil/dds/participant.hpp"
#include "vil/node/inbound_topic.hpp"

namespace {

std::unique_ptr<vil::dds::Participant> participant(const std::string& process, const vil::core::Clock& clock,
                                                   int domain = 85) {
  vil::dds::ParticipantOptions o;
  o.process = process;
  o.domain_id = domain;
  o.qos_file = std::string(VIL_DEPLOY_DIR) + "/qos/vil_qos.xml";
  auto p = vil::dds::Participant::create(o, clock);
  EXPECT_TRUE(p.ok()) << (p.ok() ? "" : p.error().message);
  return p.ok() ? std::move(p.value()) : nullptr;
}

TEST(ReaderLatency, ItsHistogramLeavesOutItsOwnParticipantsSamplesAndThoseStampedBeforeTheRun) {
  const vil::core::SteadyClock clock;
  auto self = participant("vil-planner", clock);
  auto other = participant("vil-twin", clock);
  ASSERT_TRUE(self && other);
  auto own_writer = self->writer<vil::msg::Heartbeat>(vil::dds::topic::kHeartbeat);
  auto other_writer = other->writer<vil::msg::Heartbeat>(vil::dds::topic::kHeartbeat);
  auto reader = self->reader<vil::msg::Heartbeat>(vil::dds::topic::kHeartbeat);
  ASSERT_TRUE(own_writer.ok() && other_writer.ok() && reader.ok());
  for (int i = 0; i < 250 && own_writer.value()->matched_readers() + other_writer.value()->matched_readers() < 2; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  vil::msg::Heartbeat heartbeat;
  constexpr int kBeforeRun = 2;
  constexpr int kOwn = 5;
  constexpr int kOther = 3;
  for (int i = 0; i < kBeforeRun; ++i) other_writer.value()->publish(heartbeat);
  vil::node::InboundTopic base(reader.value().base());
  base.measure_latency_from(clock.now_ns());
  for (int i = 0; i < kOwn; ++i) own_writer.value()->publish(heartbeat);
  for (int i = 0; i < kOther; ++i) other_writer.value()->publish(heartbeat);
  constexpr auto kAll = static_cast<std::uint64_t>(kBeforeRun + kOwn + kOther);
  for (int i = 0; i < 250 && base.samples_received() < kAll; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    self->drain_readers();
  }
  EXPECT_EQ(base.samples_received(), kAll);
  EXPECT_EQ(base.own_samples_received(), static_cast<std::uint64_t>(kOwn));
  EXPECT_EQ(base.samples_before_measurement(), static_cast<std::uint64_t>(kBeforeRun));
  EXPECT_EQ(base.latency().summary().count, static_cast<std::uint64_t>(kOther));
}

// A peer reader hears the peers it names and no one else: not its own
// process, not a process outside the list. A plain reader hears every writer.
TEST(ReaderLatency, APeerReaderMatchesThePeersWritersButNotItsOwnProcesssNorOthers) {
  const vil::core::SteadyClock clock;
  auto self = participant("vil-planner", clock, 84);
  auto peer = participant("vil-twin", clock, 84);
  auto outsider = participant("vil-spat-ingest", clock, 84);
  auto observer = participant("vil-recorder", clock, 84);
  ASSERT_TRUE(self && peer && outsider && observer);
  const std::vector<std::string> run = {"vil-planner", "vil-twin"};
  auto peers_only = self->peer_reader<vil::msg::Heartbeat>(vil::dds::topic::kHeartbeat, run);
  auto every_writer = observer->reader<vil::msg::Heartbeat>(vil::dds::topic::kHeartbeat);
  ASSERT_TRUE(peers_only.ok() && every_writer.ok());
  vil::node::InboundTopic peers_only_in(peers_only.value().base());
  vil::node::InboundTopic every_writer_in(every_writer.value().base());
  std::vector<vil::dds::Writer<vil::msg::Heartbeat>*> writers;
  for (auto* p : {self.get(), peer.get(), outsider.get()}) {
    auto w = p->writer<vil::msg::Heartbeat>(vil::dds::topic::kHeartbeat);
    ASSERT_TRUE(w.ok());
    writers.push_back(w.value());
  }
  // Matching is seen from each side on its own: a writer that has not yet
  // matched a reader never sends it what it writes (the heartbeat is volatile).
  const std::vector<int> readers_of = {1, 2, 1};  // self's: the observer only; the peer's: both readers
  const auto all_matched = [&] {
    for (std::size_t k = 0; k < writers.size(); ++k) {
      if (writers[k]->matched_readers() < readers_of[k]) return false;
    }
    return every_writer.value().base().matched_writers() >= 3;
  };
  for (int i = 0; i < 250 && !all_matched(); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  EXPECT_EQ(every_writer.value().base().matched_writers(), 3);
  for (std::size_t k = 0; k < writers.size(); ++k) EXPECT_EQ(writers[k]->matched_readers(), readers_of[k]) << k;
  EXPECT_EQ(peers_only.value().base().matched_writers(), 1);
  EXPECT_TRUE(peers_only.value().base().peers_only());
  // The start-up handshake expects of it the writers of the run but its own.
  EXPECT_TRUE(self->readers_matched(run, nullptr));
  vil::msg::Heartbeat heartbeat;
  for (auto* w : writers) w->publish(heartbeat);
  for (int i = 0; i < 250 && every_writer_in.samples_received() < 3; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    self->drain_readers();
    observer->drain_readers();
  }
  self->drain_readers();
  EXPECT_EQ(every_writer_in.samples_received(), 3U);
  EXPECT_EQ(peers_only_in.samples_received(), 1U);
  EXPECT_EQ(peers_only_in.last_sequence_from("vil-twin"), 1U);
}

// A sample left in the reader's history shows that time in its wait for the
// take, not in the transport; under a simulated clock, whose stamps do not
// compare with Fast DDS's, the latency is not split.
TEST(ReaderLatency, ItsLatencySplitsAtFastDdsReceptionIntoTransportAndTheWaitForTheTake) {
  const vil::core::SteadyClock steady;
  vil::core::LockstepClock simulated;
  auto self = participant("vil-planner", steady, 83);
  auto lockstep = participant("vil-actuator", simulated, 83);
  auto other = participant("vil-twin", steady, 83);
  ASSERT_TRUE(self && lockstep && other);
  auto writer = other->writer<vil::msg::Heartbeat>(vil::dds::topic::kHeartbeat);
  auto reader = self->reader<vil::msg::Heartbeat>(vil::dds::topic::kHeartbeat);
  auto lockstep_reader = lockstep->reader<vil::msg::Heartbeat>(vil::dds::topic::kHeartbeat);
  ASSERT_TRUE(writer.ok() && reader.ok() && lockstep_reader.ok());
  for (int i = 0; i < 250 && writer.value()->matched_readers() < 2; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_EQ(writer.value()->matched_readers(), 2);
  constexpr int kSamples = 3;
  constexpr std::int64_t kLeftInHistoryNs = 60'000'000;
  vil::msg::Heartbeat heartbeat;
  for (int i = 0; i < kSamples; ++i) writer.value()->publish(heartbeat);
  std::this_thread::sleep_for(std::chrono::nanoseconds(kLeftInHistoryNs));
  vil::node::InboundTopic base(reader.value().base());
  vil::node::InboundTopic lockstep_base(lockstep_reader.value().base());
  for (int i = 0; i < 250 && (base.samples_received() < kSamples || lockstep_base.samples_received() < kSamples); ++i) {
    self->drain_readers();
    lockstep->drain_readers();
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_EQ(base.latency().count(), static_cast<std::uint64_t>(kSamples));
  const auto transport = base.source_to_reception().summary();
  const auto take_wait = base.reception_to_take().summary();
  EXPECT_EQ(transport.count, static_cast<std::uint64_t>(kSamples));
  EXPECT_EQ(take_wait.count, static_cast<std::uint64_t>(kSamples));
  EXPECT_GE(take_wait.min_ns, kLeftInHistoryNs);
  EXPECT_LT(transport.max_ns, kLeftInHistoryNs / 2);
  EXPECT_EQ(transport.negative, 0U);
  // Each sample's latency is its two parts' sum.
  EXPECT_GE(base.latency().summary().min_ns, take_wait.min_ns);
  ASSERT_EQ(lockstep_base.latency().count(), static_cast<std::uint64_t>(kSamples));
  EXPECT_EQ(lockstep_base.reception_to_take().count(), 0U);
  EXPECT_EQ(lockstep_base.source_to_reception().count(), 0U);
}

}  // namespace

namespace {

// A gated reader delivers nothing until a manifest lists a sample, then
// every held sample of that writer up to the listed sequence number, in
// arrival order, stamped with the release time; another writer's wait.
TEST(ReaderLatency, AGatedReaderHoldsSamplesUntilAManifestListsThem) {
  const vil::core::SteadyClock clock;
  auto self = participant("vil-planner", clock, 82);
  auto twin = participant("vil-twin", clock, 82);
  auto ingest = participant("vil-spat-ingest", clock, 82);
  ASSERT_TRUE(self && twin && ingest);
  auto twin_writer = twin->writer<vil::msg::Heartbeat>(vil::dds::topic::kHeartbeat);
  auto ingest_writer = ingest->writer<vil::msg::Heartbeat>(vil::dds::topic::kHeartbeat);
  auto reader = self->reader<vil::msg::Heartbeat>(vil::dds::topic::kHeartbeat);
  ASSERT_TRUE(twin_writer.ok() && ingest_writer.ok() && reader.ok());
  // Both sides must have matched: a writer sends nothing to a reader it has not matched yet.
  const auto matched = [&] {
    return reader.value().base().matched_writers() == 2 && twin_writer.value()->matched_readers() == 1 &&
           ingest_writer.value()->matched_readers() == 1;
  };
  ASSERT_TRUE(vil::test::wait_until(matched, 5.0));
  std::vector<std::pair<std::string, std::uint64_t>> delivered;
  std::vector<std::int64_t> stamps;
  reader.value().on_message([&](const vil::msg::Heartbeat& hb, const vil::dds::SampleMeta& meta) {
    delivered.emplace_back(hb.header().source(), hb.header().sequence_number());
    stamps.push_back(meta.receive_ns);
  });
  vil::node::InboundTopic inbound(reader.value().base());
  inbound.set_gated(true);
  vil::msg::Heartbeat heartbeat;
  for (int i = 0; i < 3; ++i) twin_writer.value()->publish(heartbeat);
  ingest_writer.value()->publish(heartbeat);
  (void)vil::test::wait_until(
      [&] {
        self->drain_readers();
        return inbound.samples_received() >= 4;
      },
      5.0);
  ASSERT_EQ(inbound.held(), 4U);
  EXPECT_TRUE(delivered.empty());
  const std::string topic(vil::dds::topic::kHeartbeat);
  inbound.release({{topic, "vil-twin", 2}, {"vehicle/state", "vil-spat-ingest", 1}}, 1234);
  const std::vector<std::pair<std::string, std::uint64_t>> first = {{"vil-twin", 1}, {"vil-twin", 2}};
  EXPECT_EQ(delivered, first);
  EXPECT_EQ(stamps, (std::vector<std::int64_t>{1234, 1234}));
  EXPECT_EQ(inbound.held(), 2U);
  inbound.release({{topic, "vil-spat-ingest", 1}, {topic, "vil-twin", 3}}, 5678);
  EXPECT_EQ(delivered.size(), 4U);
  EXPECT_EQ(inbound.held(), 0U);
  EXPECT_EQ(inbound.last_sequence_from("vil-twin"), 3U);
}

}  // namespace
