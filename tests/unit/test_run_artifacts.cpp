// Run artifacts read back as they were written: a node's metrics file, and
// a recording's samples through the one decoder `vil` reads them with.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "localization.h"
#include "recording_decoder.hpp"
#include "vil/artifacts/node_metrics.hpp"
#include "vil/dds/cdr.hpp"

namespace {

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / (name + "-" + std::to_string(getpid()))).string();
}

TEST(NodeMetricsFile, ReadsBackWhatWasWrittenWithHistogramsAndCounters) {
  vil::metrics::LatencyHistogram h;
  for (int i = 1; i <= 100; ++i) h.record(i * 1000);
  vil::artifacts::NodeMetrics m;
  m.process = "vil-actuator";
  m.mode = "lockstep";
  m.transport = "shm";
  m.topics.push_back({"control/command", 100, 0, 2, 1, vil::artifacts::record_of(h), {}, {}});
  m.loops.push_back({"actuator", 10'000'000, 100, 3, vil::artifacts::record_of(h), {}});
  m.chains.push_back({"sensor_to_actuation", vil::artifacts::record_of(h)});
  m.counters = {{"failsafe_entries", 2}, {"e2e_errors_control_command", 5}};
  const auto path = temp_path("metrics.json");
  ASSERT_TRUE(vil::artifacts::write_node_metrics(path, m));
  const auto back = vil::artifacts::read_node_metrics(path);
  ASSERT_TRUE(back) << back.error().message;
  const auto* command = back.value().topic("control/command");
  ASSERT_NE(command, nullptr);
  EXPECT_EQ(command->received, 100u);
  EXPECT_EQ(command->before_run, 2u);
  EXPECT_EQ(command->latency.summary.count, 100u);
  EXPECT_NEAR(command->latency.summary.p50_us, 50.0, 50.0 * 0.04) << "within the histogram's 3 %";
  EXPECT_FALSE(command->latency.buckets_us.empty());
  EXPECT_EQ(back.value().loops.at(0).deadline_misses, 3u);
  EXPECT_EQ(back.value().counter("failsafe_entries"), 2u);
  EXPECT_EQ(back.value().counter("e2e_errors_control_command"), 5u);
  EXPECT_FALSE(back.value().counter("nothing"));
  EXPECT_FALSE(back.value().round_trip);
  std::filesystem::remove(path);
}

TEST(NodeMetricsFile, AFileWithoutAFieldIsRefusedNamingIt) {
  const auto path = temp_path("metrics_bad.json");
  std::ofstream(path) << R"({"process":"vil-twin","mode":"lockstep","topics":[],"loops":[],"chains":[],"counters":{}})";
  const auto back = vil::artifacts::read_node_metrics(path);
  ASSERT_FALSE(back);
  EXPECT_NE(back.error().message.find("transport"), std::string::npos) << back.error().message;
  EXPECT_NE(back.error().message.find(path), std::string::npos) << back.error().message;
  std::filesystem::remove(path);
}

TEST(RecordingDecoder, HandsEachTopicItsMessagesAndCountsWhatDoesNotDecode) {
  const auto db = temp_path("decoder.db");
  std::filesystem::remove(db);
  {
    auto w = vil::recording::RecordingWriter::create(db);
    ASSERT_TRUE(w) << w.error().message;
    const int loc = w.value()->add_topic("localization", "vil::msg::Localization").value();
    const int other = w.value()->add_topic("spat", "vil::msg::Spat").value();
    for (std::uint64_t i = 1; i <= 3; ++i) {
      vil::msg::Localization l;
      l.s_m(10.0 * static_cast<double>(i));
      const auto t = static_cast<std::int64_t>(i) * 10'000'000;
      ASSERT_TRUE(w.value()->write(loc, "vil-twin", i, t, t, vil::dds::to_cdr(l)));
    }
    ASSERT_TRUE(w.value()->write(loc, "vil-twin", 4, 40'000'000, 40'000'000, {0x00, 0x01, 0x00}));
    ASSERT_TRUE(w.value()->write(other, "vil-twin", 1, 50'000'000, 50'000'000, {0xff}));
  }
  auto reader = vil::recording::RecordingReader::open(db);
  ASSERT_TRUE(reader) << reader.error().message;
  std::vector<double> s_m;
  int samples = 0;
  vil::front::RecordingDecoder decoder;
  decoder.on_any([&](const vil::recording::RecordedSample&) { ++samples; })
      .on<vil::msg::Localization>(
          "localization",
          [&](const vil::msg::Localization& l, const vil::recording::RecordedSample&) { s_m.push_back(l.s_m()); });
  ASSERT_TRUE(decoder.read(*reader.value()));
  EXPECT_EQ(s_m, (std::vector<double>{10.0, 20.0, 30.0}));
  EXPECT_EQ(samples, 5);
  ASSERT_EQ(decoder.undecodable().size(), 1u) << "a topic without a handler is not decoded";
  EXPECT_EQ(decoder.undecodable().at("localization"), 1u);
  EXPECT_EQ(decoder.undecodable_summary(), "1 on localization");
  reader.value().reset();
  std::filesystem::remove(db);
}

}  // namespace
