#include <gtest/gtest.h>

#include "vil/config/parameter_table.hpp"

namespace {

using vil::config::ConfigReader;

constexpr const char* kYaml = R"(# file header
runtime:
  # sent this far into its period
  heartbeat_phase_s: 0.0075
planner:
  rate_hz: 1          # paper: 1 Hz
  mode: vehicle_state # vehicle_state | clock
  label: "a # not a comment"   # the label
  lanes: [0, 1]
)";

TEST(ParameterTable, CommentsAfterAValueOrRightAboveItBelongToTheKey) {
  const auto c = vil::config::yaml_key_comments(kYaml);
  EXPECT_EQ(c.at("runtime.heartbeat_phase_s"), "sent this far into its period");
  EXPECT_EQ(c.at("planner.rate_hz"), "paper: 1 Hz");
  EXPECT_EQ(c.at("planner.mode"), "vehicle_state | clock");
  EXPECT_EQ(c.at("planner.label"), "the label") << "a '#' inside quotes starts no comment";
  EXPECT_EQ(c.at("planner.lanes"), "");
}

TEST(ParameterTable, ListsEveryKeyReadWithItsUnitRangeValueAndMeaning) {
  auto r = ConfigReader::from_string(kYaml, "test.yaml");
  auto rt = r.section("runtime");
  (void)rt.number("heartbeat_phase_s", 0.0, 0.5);
  auto p = r.section("planner");
  (void)p.number("rate_hz", 0.1, 20.0);
  (void)p.choice("mode", {"vehicle_state", "clock"});
  (void)p.text("label");
  (void)p.integer_list("lanes", 0, 5);
  ASSERT_TRUE(r.finish());
  const std::string table = vil::config::parameter_table_markdown(r.parameters(), vil::config::yaml_key_comments(kYaml));
  EXPECT_NE(table.find("| `runtime.heartbeat_phase_s` | s | [0, 0.5] | `0.0075` | sent this far into its period |"),
            std::string::npos)
      << table;
  EXPECT_NE(table.find("| `planner.rate_hz` | Hz | [0.1, 20] | `1` | paper: 1 Hz |"), std::string::npos) << table;
  EXPECT_NE(table.find("| `planner.mode` |  | {clock, vehicle_state} | `vehicle_state` | vehicle_state \\| clock |"),
            std::string::npos)
      << table;
  EXPECT_NE(table.find("| `planner.lanes` |  | each in [0, 5] | `[0, 1]` |"), std::string::npos) << table;
}

TEST(ParameterTable, AKeyThatFailsItsCheckIsNotListed) {
  auto r = ConfigReader::from_string("a_s: 9\nb_m: 1\n", "test.yaml");
  (void)r.number("a_s", 0.0, 1.0);
  (void)r.number("b_m", 0.0, 2.0);
  EXPECT_FALSE(r.finish());
  ASSERT_EQ(r.parameters().size(), 1u);
  EXPECT_EQ(r.parameters()[0].key, "b_m");
}

TEST(ParameterTable, UnitsComeFromTheNamesSuffix) {
  EXPECT_EQ(vil::config::unit_of("accel_max_mps2"), "m/s²");
  EXPECT_EQ(vil::config::unit_of("speed_limit_mps"), "m/s");
  EXPECT_EQ(vil::config::unit_of("lane_planner_time_weight_j_per_s"), "J/s");
  EXPECT_EQ(vil::config::unit_of("drive_engage_torque_nm"), "N·m");
  EXPECT_EQ(vil::config::unit_of("lane_count"), "");
}

}  // namespace
