// vil latency --secure's comparison: the figures of each topic and chain
// both passes measured, side by side; what one pass lacks, or neither
// received, is left out; the report reads back as written.
#include <gtest/gtest.h>

#include "security_cost.hpp"

namespace {

namespace a = vil::artifacts;

a::HistogramRecord histogram(std::uint64_t count, double p50_us, double p99_us) {
  a::HistogramRecord h;
  h.summary.count = count;
  h.summary.p50_us = p50_us;
  h.summary.p99_us = p99_us;
  return h;
}

a::NodeMetrics actuator(double scale, bool with_trajectory) {
  a::NodeMetrics m;
  m.process = "vil-actuator";
  m.topics.push_back({"control/command", 400, 0, 0, 0, histogram(400, 100 * scale, 200 * scale), {}, {}});
  m.topics.push_back({"operator/request", 0, 0, 0, 0, histogram(0, 0, 0), {}, {}});
  if (with_trajectory) m.topics.push_back({"plan/trajectory", 20, 0, 0, 0, histogram(20, 250, 300), {}, {}});
  m.chains.push_back({"sensor_to_command", histogram(400, 400 * scale, 600 * scale)});
  return m;
}

TEST(SecurityCost, PairsWhatBothPassesMeasured) {
  a::NodeMetrics twin;
  twin.process = "vil-twin";
  const auto cost = vil::front::security_cost({actuator(1.0, true), twin}, {actuator(2.0, false)});
  ASSERT_EQ(cost.rows.size(), 2U);
  EXPECT_EQ(cost.rows[0].item, "control/command");
  EXPECT_EQ(cost.rows[0].plain_p99_us, 200.0);
  EXPECT_EQ(cost.rows[0].secure_p99_us, 400.0);
  EXPECT_EQ(cost.rows[1].item, "chain sensor_to_command");
  EXPECT_EQ(cost.rows[1].secure_p50_us, 800.0);
  EXPECT_NE(vil::front::security_cost_table(cost).find("2.00"), std::string::npos);
}

TEST(SecurityCost, ItsReportReadsBackAsWritten) {
  auto cost = vil::front::security_cost({actuator(1.0, true)}, {actuator(1.5, true)});
  cost.plain_dir = "/tmp/x/plain";
  cost.secure_dir = "/tmp/x/secure";
  const std::string path = ::testing::TempDir() + "security_cost.json";
  ASSERT_TRUE(vil::front::write_security_cost(path, cost).ok());
  const auto back = vil::front::read_security_cost(path);
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(back.value().secure_dir, "/tmp/x/secure");
  ASSERT_EQ(back.value().rows.size(), cost.rows.size());
  for (std::size_t i = 0; i < cost.rows.size(); ++i) {
    EXPECT_EQ(back.value().rows[i].item, cost.rows[i].item);
    EXPECT_EQ(back.value().rows[i].secure_p99_us, cost.rows[i].secure_p99_us);
  }
  EXPECT_FALSE(vil::front::read_security_cost(::testing::TempDir() + "no_such_report.json").ok());
}

}  // namespace
