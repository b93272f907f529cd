// Integration: `vil latency` runs the stack in real time, then its two
// baselines, and writes the report (JSON, PNG) with every figure beside its
// baseline.
#include <gtest/gtest.h>

#include <filesystem>
#include <regex>

#include "process_helpers.hpp"

namespace {

double number_after(const std::string& text, const std::string& key) {
  std::smatch m;
  const std::regex re("\"" + key + "\": ?(-?[0-9.]+)");
  return std::regex_search(text, m, re) ? std::stod(m[1]) : -1.0;
}

}  // namespace

TEST(Latency, ReportsTopicsChainLoopsAndBothBaselines) {
  const auto dir = vil::test::temp_file("latency", "");
  std::filesystem::remove_all(dir);
  const auto r = vil::test::run_command(
      vil::test::bin("vil") + " latency --duration-s 10 --baseline-s 4 --domain 96 --dir " + dir, 120);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string json = vil::test::read_file(dir + "/latency.json");
  ASSERT_FALSE(json.empty());
  // Every topic of the closed loop was measured at its receiver, with a ratio to the DDS baseline.
  for (const char* topic : {"localization", "world/vehicles", "spat", "plan/trajectory", "control/command",
                            "vehicle/state", "actuator/status", "health/heartbeat"}) {
    EXPECT_NE(json.find("\"topic\": \"" + std::string(topic) + "\""), std::string::npos) << topic;
  }
  EXPECT_NE(json.find("\"ratio_p99\""), std::string::npos);
  EXPECT_NE(json.find("\"chain\": \"sensor_to_actuation\""), std::string::npos);
  const auto chain_p99_us = number_after(json.substr(json.find("\"chains\"")), "p99_us");
  EXPECT_GT(chain_p99_us, 0.0);
  EXPECT_LT(chain_p99_us, 1e6) << "a chain longer than a second is a broken measurement";
  EXPECT_GT(number_after(json.substr(json.find("\"dds_round_trip\"")), "count"), 100.0) << "ping-pong baseline";
  EXPECT_GT(number_after(json.substr(json.find("\"cyclictest\"")), "count"), 100.0) << "cyclictest baseline";
  EXPECT_NE(json.find("\"cyclictest_p99_us\""), std::string::npos) << "actuator loop set against cyclictest";
  EXPECT_NE(r.output.find("end-to-end chain sensor_to_actuation"), std::string::npos) << r.output;
  ASSERT_TRUE(std::filesystem::exists(dir + "/latency.png"));
  EXPECT_GT(std::filesystem::file_size(dir + "/latency.png"), 10'000U);
}
