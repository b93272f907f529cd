// Real Fast DDS in one process: a lockstep process's readers request no
// deadline (ParticipantOptions::reader_deadlines), a real-time process's
// request the QoS file's, and a reader that requests none still matches a
// writer that offers one.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "control.h"
#include "localization.h"
#include "vil/core/clock.hpp"
#include "vil/dds/participant.hpp"

namespace {

std::unique_ptr<vil::dds::Participant> participant(const std::string& process, bool reader_deadlines,
                                                   const vil::core::Clock& clock) {
  vil::dds::ParticipantOptions o;
  o.process = process;
  o.domain_id = 86;
  o.qos_file = std::string(VIL_DEPLOY_DIR) + "/qos/vil_qos.xml";
  o.reader_deadlines = reader_deadlines;
  auto p = vil::dds::Participant::create(o, clock);
  EXPECT_TRUE(p.ok()) << (p.ok() ? "" : p.error().message);
  return p.ok() ? std::move(p.value()) : nullptr;
}

TEST(ReaderDeadlines, RealTimeReadersRequestTheQosFilesDeadlineLockstepReadersNone) {
  const vil::core::SteadyClock clock;
  auto realtime = participant("vil-planner", true, clock);
  auto lockstep = participant("vil-recorder", false, clock);
  ASSERT_TRUE(realtime && lockstep);
  auto a = realtime->reader<vil::msg::Localization>(vil::dds::topic::kLocalization);
  auto b = lockstep->reader<vil::msg::Localization>(vil::dds::topic::kLocalization);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(a.value().base().requested_deadline_ns(), std::optional<std::int64_t>(250'000'000));
  EXPECT_EQ(b.value().base().requested_deadline_ns(), std::nullopt);
}

TEST(ReaderDeadlines, AReaderWithoutADeadlineReceivesFromAWriterThatOffersOne) {
  const vil::core::SteadyClock clock;
  auto writer_side = participant("vil-planner", true, clock);
  auto reader_side = participant("vil-actuator", false, clock);
  ASSERT_TRUE(writer_side && reader_side);
  auto writer = writer_side->writer<vil::msg::ControlCommand>(vil::dds::topic::kControlCommand);
  auto reader = reader_side->reader<vil::msg::ControlCommand>(vil::dds::topic::kControlCommand);
  ASSERT_TRUE(writer.ok() && reader.ok());
  int received = 0;
  reader.value().on_message([&](const vil::msg::ControlCommand&, const vil::dds::SampleMeta&) { ++received; });
  vil::msg::ControlCommand command;
  for (int i = 0; i < 250 && received == 0; ++i) {
    if (writer.value()->matched_readers() > 0) writer.value()->publish(command);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    reader_side->drain_readers();
  }
  EXPECT_GT(received, 0) << "the writer offering a deadline never delivered to the reader requesting none";
}

}  // namespace
