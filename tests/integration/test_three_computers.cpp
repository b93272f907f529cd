// Integration: the paper's three computers as three network namespaces
// (deploy/netns/three_computers.sh): vil-twin in "laptop", vil-planner in
// "rugged-pc", vil-actuator in "mabx", DDS over UDP across a bridge and the
// CAN link as CAN over UDP between laptop and mabx.
#include <gtest/gtest.h>

#include <map>

#include "actuator.h"
#include "process_helpers.hpp"
#include "vil/dds/cdr.hpp"
#include "vil/recording/recording.hpp"

namespace {

const std::string kScript = std::string(VIL_DEPLOY_DIR) + "/netns/three_computers.sh";

bool namespaces_left() {
  const auto netns = vil::test::run_command("ip netns list", 10).output;
  const auto links = vil::test::run_command("ip -o link show", 10).output;
  return netns.find("laptop") != std::string::npos || netns.find("rugged-pc") != std::string::npos ||
         netns.find("mabx") != std::string::npos || links.find("vilbr0:") != std::string::npos;
}

}  // namespace

// 40 s of run for at least 20 s ENGAGED: the start (SUMO's warm-up, discovery
// across the bridge) takes a few seconds, many more in the sanitizer tier.
TEST(ThreeComputers, ClosedLoopAcrossThreeNamespacesForTwentySeconds) {
  const auto db = vil::test::temp_file("three_computers", ".db");
  vil::test::remove_recording(db);
  const auto r = vil::test::run_command(
      "env VIL_BIN_DIR=" + std::string(VIL_BIN_DIR) + " " + kScript + " --duration-s 40 --domain 79 --record " + db,
      120);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("three_computers: completed"), std::string::npos) << r.output;
  EXPECT_FALSE(namespaces_left()) << "the script left its namespaces or bridge behind";

  auto reader = vil::recording::RecordingReader::open(db);
  ASSERT_TRUE(reader) << db;
  std::map<std::string, int> samples;
  std::int64_t first_engaged = -1, last_stamp = 0, left_engaged = -1;
  std::string left_for;
  ASSERT_TRUE(reader.value()->for_each("", [&](const vil::recording::RecordedSample& s) {
    ++samples[s.topic + " from " + s.source];
    if (s.topic != "actuator/status") return true;
    vil::msg::ActuatorStatus a;
    EXPECT_TRUE(vil::dds::from_cdr(s.data, a));
    last_stamp = s.source_stamp_ns;
    if (a.state() == vil::msg::ACTUATOR_ENGAGED && first_engaged < 0) first_engaged = s.source_stamp_ns;
    if (first_engaged >= 0 && a.state() != vil::msg::ACTUATOR_ENGAGED && left_engaged < 0) {
      left_engaged = s.source_stamp_ns;
      left_for = a.reason();
    }
    return true;
  }));
  // Every topic of the closed loop flowed between the namespaces, at about its rate.
  const std::map<std::string, int> at_least = {
      {"localization from vil-twin", 1000},
      {"world/vehicles from vil-twin", 100},
      {"spat from vil-twin", 100},
      {"plan/trajectory from vil-planner", 10},
      {"plan/lane_decision from vil-planner", 10},
      {"control/command from vil-planner", 200},
      {"vehicle/state from vil-actuator", 1000},
      {"energy/measurement from vil-actuator", 100},
      {"actuator/status from vil-actuator", 100},
      {"health/heartbeat from vil-twin", 10},
      {"health/heartbeat from vil-planner", 10},
      {"health/heartbeat from vil-actuator", 10},
  };
  for (const auto& [stream, n] : at_least) {
    EXPECT_GE(samples[stream], n) << stream;
  }
  ASSERT_GE(first_engaged, 0) << "the actuator unit never engaged";
  // The processes' ends are not simultaneous (the twin going first is a CAN
  // timeout for the actuator unit): judged are the 20 s from engagement.
  constexpr std::int64_t kEngagedWindowNs = 20'000'000'000;
  EXPECT_TRUE(left_engaged < 0 || left_engaged - first_engaged > kEngagedWindowNs)
      << "left ENGAGED (" << left_for << ") " << 1e-9 * static_cast<double>(left_engaged - first_engaged)
      << " s after engaging";
  EXPECT_GE(last_stamp - first_engaged, kEngagedWindowNs) << "the run ended less than 20 s after engaging";
  vil::test::remove_recording(db);
}

TEST(ThreeComputers, TearsDownAfterAFailure) {
  // A scenario the twin refuses: the run fails, and nothing of the network is left.
  const auto r = vil::test::run_command("env VIL_BIN_DIR=" + std::string(VIL_BIN_DIR) + " " + kScript +
                                            " --duration-s 20 --domain 79 --scenario /nonexistent.yaml",
                                        60);
  EXPECT_NE(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("exited early"), std::string::npos) << r.output;
  EXPECT_FALSE(namespaces_left()) << "the script left its namespaces or bridge behind";
}

TEST(ThreeComputers, RefusesAnUnknownOption) {
  const auto r = vil::test::run_command(kScript + " --durration-s 5", 20);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("unknown option '--durration-s'"), std::string::npos) << r.output;
}
