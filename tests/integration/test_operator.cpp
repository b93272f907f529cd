// Integration: the operator's requests (vil operator engage|reset) to the
// real vil-actuator, closed over CAN-over-UDP around the virtual vehicle: a
// latched fault stays latched until a reset, and with auto_engage off the
// unit engages only when asked.
#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <thread>

#include "planner_vehicle_stand_in.hpp"
#include "process_helpers.hpp"

using vil::msg::ActuatorState;
using vil::test::bin;

namespace {

struct OperatorStep {
  std::string action;
  double at_s = 0.0;
  vil::test::CommandResult result;
  std::int64_t started_ns = 0;
};

struct LoopRun {
  std::vector<std::pair<std::int64_t, ActuatorState>> states;
  std::vector<OperatorStep> ops;
};

// vil-actuator (with `config`) against the stand-in for kRunS; each `vil
// operator ACTION` of `ops` runs at its time (waiting up to `op_timeout_s`
// for the unit: each is a new DDS participant, and its discovery on a
// loaded machine can take seconds); commands are sent while `commanding(t)`.
// The run outlasts the last action by more than two such waits, so a late
// action still finds the unit running.
constexpr double kRunS = 26.0;

LoopRun run_loop(int domain, const std::string& config, const std::vector<std::pair<std::string, double>>& actions,
                 std::function<bool(double)> commanding, double op_timeout_s = 8.0) {
  const int port = 29500 + 2 * domain;
  const std::string actuator_uri = "udp:127.0.0.1:" + std::to_string(port) + ",127.0.0.1:" + std::to_string(port + 1);
  const std::string vehicle_uri = "udp:127.0.0.1:" + std::to_string(port + 1) + ",127.0.0.1:" + std::to_string(port);
  const auto log = vil::test::temp_file("operator_actuator", ".log");
  const auto actuator = vil::test::spawn(
      {bin("vil-actuator"), "--domain", std::to_string(domain), "--config", config, "--can-bus", actuator_uri,
       "--peers", "vil-planner,vil-actuator", "--duration-s", std::to_string(kRunS + 1.0)},
      log);
  auto runtime = vil::node::NodeRuntime::create(vil::test::planner_runtime_options(domain, kRunS));
  EXPECT_TRUE(runtime);
  LoopRun out;
  for (const auto& [action, at_s] : actions) out.ops.push_back({action, at_s, {}, 0});
  if (!runtime) {
    return out;
  }
  vil::test::PlannerAndVehicle loop(*runtime.value(), vehicle_uri);
  loop.commanding = std::move(commanding);
  EXPECT_TRUE(loop.wire());
  const vil::core::SteadyClock clock;
  const std::int64_t start_ns = clock.now_ns();
  std::thread op([&] {
    for (auto& step : out.ops) {
      std::this_thread::sleep_until(
          std::chrono::steady_clock::time_point(std::chrono::nanoseconds(start_ns + vil::core::s_to_ns(step.at_s))));
      step.started_ns = clock.now_ns();
      step.result =
          vil::test::run_command(bin("vil") + " operator " + step.action + " --domain " + std::to_string(domain) +
                                 " --name test --timeout-s " + std::to_string(op_timeout_s));
    }
  });
  EXPECT_EQ(runtime.value()->run(), 0);
  op.join();
  EXPECT_EQ(vil::test::wait_exit(actuator, 20), 0) << vil::test::read_file(log);
  out.states = loop.states;
  return out;
}

// The first time at or after `from_ns` the unit reported `state` (-1: never).
std::int64_t first(const LoopRun& r, ActuatorState state, std::int64_t from_ns) {
  for (const auto& [t, s] : r.states) {
    if (t >= from_ns && s == state) {
      return t;
    }
  }
  return -1;
}

std::string actuator_config(bool auto_engage) {
  const auto path = vil::test::temp_file("operator_actuator", ".yaml");
  std::ifstream in(std::string(VIL_DEPLOY_DIR) + "/config/actuator.yaml");
  std::ofstream out(path);
  std::string line;
  while (std::getline(in, line)) {
    if (line.find("auto_engage:") != std::string::npos) {
      line = std::string("  auto_engage: ") + (auto_engage ? "true" : "false");
    }
    out << line << "\n";
  }
  return path;
}

}  // namespace

TEST(Operator, ALatchedFaultHoldsUntilTheOperatorResetsItAndOnlyTheOperatorEngagesAgain) {
  // Commands stop from 3 to 4.5 s: command timeout, FAILSAFE, a stop; they
  // resume, the fault stays latched; the reset at 6.5 s clears it, and with
  // auto_engage on the unit still waits in READY for the engage at 8.5 s.
  const auto r = run_loop(69, actuator_config(true), {{"reset", 6.5}, {"engage", 8.5}},
                          [](double t) { return t < 3.0 || t > 4.5; });
  ASSERT_FALSE(r.states.empty());
  const auto& reset = r.ops[0];
  const auto& engage = r.ops[1];
  const auto engaged = first(r, vil::msg::ACTUATOR_ENGAGED, 0);
  const auto failsafe = first(r, vil::msg::ACTUATOR_FAILSAFE, 0);
  ASSERT_GE(engaged, 0);
  ASSERT_GT(failsafe, engaged);
  EXPECT_EQ(reset.result.exit_code, 0) << reset.result.output;
  // The 10 Hz status may already show READY (INIT passes in one cycle when
  // every stream is healthy): the reset is shown by leaving FAILSAFE.
  EXPECT_NE(reset.result.output.find("vil-actuator: FAILSAFE -> "), std::string::npos) << reset.result.output;
  EXPECT_EQ(reset.result.output.find("-> FAILSAFE"), std::string::npos) << reset.result.output;
  for (const auto& [t, s] : r.states) {
    if (t > failsafe && t < reset.started_ns) {
      EXPECT_EQ(s, vil::msg::ACTUATOR_FAILSAFE) << "the fault did not stay latched";
    }
    if (t > reset.started_ns && t < engage.started_ns) {
      EXPECT_NE(s, vil::msg::ACTUATOR_ENGAGED) << "the reset handed authority back without an engage";
    }
  }
  EXPECT_GT(first(r, vil::msg::ACTUATOR_READY, reset.started_ns), 0) << "not READY after the reset";
  EXPECT_EQ(engage.result.exit_code, 0) << engage.result.output;
  EXPECT_NE(engage.result.output.find("READY -> ENGAGED"), std::string::npos) << engage.result.output;
  EXPECT_GT(first(r, vil::msg::ACTUATOR_ENGAGED, engage.started_ns), 0) << "not engaged after the operator's engage";
}

TEST(Operator, WithAutoEngageOffTheUnitEngagesOnlyWhenAsked) {
  const auto r = run_loop(70, actuator_config(false), {{"engage", 4.0}}, [](double) { return true; });
  const auto& op = r.ops[0];
  const auto ready = first(r, vil::msg::ACTUATOR_READY, 0);
  ASSERT_GE(ready, 0);
  EXPECT_EQ(first(r, vil::msg::ACTUATOR_ENGAGED, 0) < op.started_ns, false) << "engaged before it was asked";
  EXPECT_EQ(op.result.exit_code, 0) << op.result.output;
  EXPECT_NE(op.result.output.find("READY -> ENGAGED"), std::string::npos) << op.result.output;
  EXPECT_GT(first(r, vil::msg::ACTUATOR_ENGAGED, op.started_ns), 0);
}

TEST(Operator, AResetWithNoFaultHasNoEffectAndSaysSo) {
  const auto r = run_loop(
      71, actuator_config(true), {{"reset", 2.0}}, [](double) { return true; }, 4.0);
  EXPECT_EQ(r.ops[0].result.exit_code, 1) << r.ops[0].result.output;
  EXPECT_NE(r.ops[0].result.output.find("stays ENGAGED"), std::string::npos) << r.ops[0].result.output;
}
