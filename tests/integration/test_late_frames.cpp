// Integration, real time: the actuator unit against a vehicle whose CAN
// frames come in just after the unit's period starts. With both on the same
// 10 ms grid of the steady clock (runtime.period_grid_s) and both periods at
// phase 0, each of the vehicle's frames is sent at the instant the unit
// reads, and is late; the unit waits for it (late_frame_retry_s), and after
// 10 late periods in 100 moves its periods 3 ms later, where the frames are
// in before the period starts.
#include <gtest/gtest.h>

#include <regex>
#include <string>

#include "process_helpers.hpp"

using vil::test::bin;
using vil::test::write_config;

namespace {

struct LateFrameCounts {
  long on_time = -1;
  long waited = -1;
  long went_without = -1;
  long moves = -1;
};

LateFrameCounts parse_exit_line(const std::string& log) {
  const std::regex line(
      R"(vehicle/state: (\d+) periods on time, (\d+) waited for a late dynamics frame, (\d+) went without it; )"
      R"(the periods moved (\d+) times)");
  std::smatch m;
  LateFrameCounts c;
  if (std::regex_search(log, m, line)) {
    c = {std::stol(m[1]), std::stol(m[2]), std::stol(m[3]), std::stol(m[4])};
  }
  return c;
}

}  // namespace

TEST(LateFrames, InPhaseWithTheVehicleTheUnitMovesItsPeriodsOnceAndThenHasItsFramesOnTime) {
  const std::string on_grid = "period_grid_s: 0.01";
  const auto twin_cfg = write_config("late_twin", "twin.yaml", "period_grid_s: 0 ", on_grid);
  const auto actuator_cfg = write_config("late_actuator", "actuator.yaml", "period_grid_s: 0 ", on_grid);
  const std::vector<std::string> common = {"--domain",     "87", "--mode",  "realtime",
                                           "--duration-s", "8",  "--peers", "vil-twin,vil-planner,vil-actuator"};
  const auto with = [&](const std::string& process, std::vector<std::string> extra) {
    std::vector<std::string> argv = {bin(process)};
    argv.insert(argv.end(), common.begin(), common.end());
    argv.insert(argv.end(), extra.begin(), extra.end());
    return argv;
  };
  const auto twin_log = vil::test::temp_file("late_twin", ".log");
  const auto planner_log = vil::test::temp_file("late_planner", ".log");
  const auto actuator_log = vil::test::temp_file("late_actuator", ".log");
  const pid_t twin = vil::test::spawn(
      with("vil-twin", {"--config", twin_cfg, "--scenario", std::string(VIL_DEPLOY_DIR) + "/scenarios/short.yaml"}),
      twin_log);
  const pid_t planner = vil::test::spawn(with("vil-planner", {}), planner_log);
  const pid_t actuator = vil::test::spawn(with("vil-actuator", {"--config", actuator_cfg}), actuator_log);
  EXPECT_EQ(vil::test::wait_exit(actuator, 60), 0) << vil::test::read_file(actuator_log);
  EXPECT_EQ(vil::test::wait_exit(planner, 30), 0) << vil::test::read_file(planner_log);
  EXPECT_EQ(vil::test::wait_exit(twin, 30), 0) << vil::test::read_file(twin_log);

  const std::string log = vil::test::read_file(actuator_log);
  const auto c = parse_exit_line(log);
  ASSERT_GE(c.on_time, 0) << "no late-frame line in the actuator unit's log:\n" << log;
  EXPECT_EQ(c.moves, 1) << log;
  EXPECT_GE(c.waited, 10) << "the frames were not late before the move:\n" << log;
  EXPECT_GT(c.on_time, 3 * (c.waited + c.went_without)) << "the frames stayed late after the move:\n" << log;
}
