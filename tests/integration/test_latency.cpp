// Integration: `vil latency` runs the stack in real time with its two
// baselines beside it, and writes the report (JSON, PNG) with every figure
// beside its baseline.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "process_helpers.hpp"
#include "security_cost.hpp"
#include "vil/artifacts/node_metrics.hpp"

namespace {

using json = nlohmann::json;

json read_json(const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    ADD_FAILURE() << "cannot open " << path;
    return json::object();
  }
  return json::parse(in);
}

// The entry of `list` whose `key` is `name`, or nullptr.
const json* entry_named(const json& list, const char* key, const std::string& name) {
  for (const auto& e : list) {
    if (e.value(key, std::string()) == name) return &e;
  }
  return nullptr;
}

// The actuator unit's actuation offset into its period, from its configuration.
double actuation_offset_s() {
  const YAML::Node actuator = YAML::LoadFile(std::string(VIL_DEPLOY_DIR) + "/config/actuator.yaml");
  for (const auto& section : actuator) {
    if (section.second.IsMap() && section.second["actuation_offset_s"]) {
      return section.second["actuation_offset_s"].as<double>();
    }
  }
  ADD_FAILURE() << "no actuation_offset_s in actuator.yaml";
  return 0.0;
}

// CPU seconds (user + system) the child used, once it has exited; -1 if it did not.
double cpu_s_at_exit(pid_t pid) {
  int status = 0;
  rusage usage{};
  if (wait4(pid, &status, 0, &usage) != pid || !WIFEXITED(status)) return -1.0;
  const auto s = [](const timeval& t) { return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec); };
  return s(usage.ru_utime) + s(usage.ru_stime);
}

}  // namespace

// The baseline must not load the machine it measures beside the stack: both
// ends sleep in DDS's wait set between samples (the pong once waited with a
// zero timeout, in a loop, for the length of the baseline).
TEST(Latency, ThePingPongSleepsBetweenSamples) {
  const std::vector<std::string> common = {"--domain", "99", "--transport", "shm"};
  auto args = [&](const char* role, const char* duration_s) {
    std::vector<std::string> a = {vil::test::bin("vil-dds-pingpong"), role, "--duration-s", duration_s};
    a.insert(a.end(), common.begin(), common.end());
    return a;
  };
  const pid_t pong = vil::test::spawn(args("pong", "4"), vil::test::temp_file("pong", ".log"));
  const auto ping_log = vil::test::temp_file("ping", ".log");
  const pid_t ping = vil::test::spawn(args("ping", "3"), ping_log);
  const double ping_cpu_s = cpu_s_at_exit(ping);
  const double pong_cpu_s = cpu_s_at_exit(pong);
  EXPECT_NE(vil::test::read_file(ping_log).find("round trip: "), std::string::npos);
  EXPECT_GE(ping_cpu_s, 0.0);
  EXPECT_GE(pong_cpu_s, 0.0);
  // Measured: about 0.15 CPU s each (0.55-0.8 s under ASan, most of it
  // start-up, on 21 December); the spinning pong took 1.2 uninstrumented.
#ifdef __SANITIZE_ADDRESS__
  constexpr double kBoundS = 1.5;
#else
  constexpr double kBoundS = 0.5;
#endif
  EXPECT_LT(ping_cpu_s, kBoundS) << "3 s of ping at 100 Hz";
  EXPECT_LT(pong_cpu_s, kBoundS) << "4 s of pong at 100 Hz";
}

TEST(Latency, ABadConfigurationStopsItBeforeAnyProcessStarts) {
  const auto dir = vil::test::temp_file("latency_bad", "");
  std::filesystem::remove_all(dir);
  const auto r = vil::test::run_command(
      vil::test::bin("vil") + " latency --duration-s 10 --domain 95 --scenario /nowhere/scenario.yaml --dir " + dir,
      60);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("/nowhere/scenario.yaml"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("latency: vil-twin refused its configuration"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("the stack runs"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir + "/vil-planner.log")) << "the stack was started";
}

TEST(Latency, ReportsTopicsChainLoopsAndBothBaselines) {
  const auto dir = vil::test::temp_file("latency", "");
  std::filesystem::remove_all(dir);
  const auto r = vil::test::run_command(
      vil::test::bin("vil") + " latency --duration-s 10 --baseline-s 4 --domain 96 --dir " + dir, 120);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const json report = read_json(dir + "/latency.json");
  // Every topic of the closed loop was measured at its receiver, with a ratio to the DDS baseline.
  for (const char* topic : {"localization", "world/vehicles", "spat", "plan/trajectory", "control/command",
                            "vehicle/state", "actuator/status", "health/heartbeat"}) {
    EXPECT_TRUE(entry_named(report["topics"], "topic", topic)) << topic;
  }
  // A p99 of fewer than 1000 samples, the topic's or its baseline's, is
  // marked: the 1 Hz heartbeat's in 10 s always.
  int marked = 0;
  for (const auto& entry : report["topics"]) {
    ASSERT_TRUE(entry.contains("ratio_p99")) << entry.dump().substr(0, 300);
    const bool few = entry.at("p99_few_samples").get<bool>();
    const double fewest = std::min(entry.at("count").get<double>(), entry.at("baseline_count").get<double>());
    EXPECT_EQ(few, fewest < 1000.0) << entry.dump().substr(0, 300);
    marked += few ? 1 : 0;
    // Its latency in two parts at Fast DDS's reception, and its baseline's.
    for (const char* parts : {"parts", "baseline_parts"}) {
      for (const char* key : {"source_to_reception", "reception_to_take"}) {
        ASSERT_TRUE(entry.contains(parts) && entry[parts].contains(key)) << parts << " " << key;
        const double p50_us = entry[parts][key].at("p50_us").get<double>();
        EXPECT_GT(p50_us, 0.0) << parts << " " << key << ": " << entry.dump().substr(0, 600);
        EXPECT_LT(p50_us, entry.at("max_us").get<double>()) << parts << " " << key;
      }
    }
  }
  EXPECT_GE(marked, 3) << "the heartbeat at each of the three processes";
  // The heartbeat is set against the ping-pong's own heartbeat, at the stack's
  // rate: a few samples at each of its two readers in 4 s of baseline, not
  // vehicle/state's hundreds, and none late for a reader that matched last.
  const json* heartbeat = entry_named(report["topics"], "topic", "health/heartbeat");
  ASSERT_NE(heartbeat, nullptr);
  EXPECT_GE(heartbeat->at("baseline_count").get<double>(), 4.0) << heartbeat->dump().substr(0, 300);
  EXPECT_LE(heartbeat->at("baseline_count").get<double>(), 12.0) << heartbeat->dump().substr(0, 300);
  // What the baseline measured is a figure for the report, not a test: a
  // bound on its p99 from a dozen samples failed on busy machines (110 ms once).
  // The ratio is the topic's p99 over the baseline's, as printed.
  const double baseline_p99_us = heartbeat->at("baseline_p99_us").get<double>();
  EXPECT_GT(baseline_p99_us, 0.0);
  EXPECT_NEAR(heartbeat->at("ratio_p99").get<double>(), heartbeat->at("p99_us").get<double>() / baseline_p99_us, 0.01);
  // Like each stack process's, the baseline's heartbeat has two readers in two processes.
  for (const char* reader : {"pong", "listener"}) {
    const auto metrics = vil::artifacts::read_node_metrics(dir + "/vil-dds-" + reader + ".json");
    ASSERT_TRUE(metrics) << metrics.error().message;
    EXPECT_NE(metrics.value().topic("health/heartbeat"), nullptr) << reader;
  }
  const json& baselines = report.at("baselines");
  const json& heartbeat_readers = baselines.at("dds_one_way").at("health/heartbeat").at("readers");
  EXPECT_TRUE(entry_named(heartbeat_readers, "receiver", "vil-dds-pong")) << heartbeat_readers.dump();
  EXPECT_TRUE(entry_named(heartbeat_readers, "receiver", "vil-dds-listener")) << heartbeat_readers.dump();
  EXPECT_NE(r.output.find("DDS baseline of health/heartbeat: p99"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("* p99 of fewer than 1000 samples"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("where the time goes"), std::string::npos) << r.output;
  // Every ratio to a baseline has its interval from the run's own samples.
  const json* state = entry_named(report["topics"], "topic", "vehicle/state");
  ASSERT_NE(state, nullptr);
  const auto interval = state->at("ratio_p99_interval_95").get<std::vector<double>>();
  ASSERT_EQ(interval.size(), 2u);
  EXPECT_GT(interval[0], 0.0);
  EXPECT_LE(interval[0], interval[1]);
  EXPECT_NE(r.output.find("95 % interval: of the ratio, from this run's samples alone"), std::string::npos) << r.output;
  // The report says how often the actuator unit failed safe: as often as its log says it entered FAILSAFE.
  const std::string actuator_log = vil::test::read_file(dir + "/vil-actuator.log");
  int failsafe_lines = 0;
  for (auto at = actuator_log.find("fail-safe: FAILSAFE"); at != std::string::npos;
       at = actuator_log.find("fail-safe: FAILSAFE", at + 1)) {
    ++failsafe_lines;
  }
  EXPECT_EQ(report.at("actuator_failsafe_entries").get<int>(), failsafe_lines) << actuator_log;
  EXPECT_EQ(r.output.find("warning: the actuator unit failed safe") != std::string::npos, failsafe_lines > 0);
  // The same run's files, as if the actuator unit had failed safe twice: the report warns.
  const auto failed = vil::test::temp_file("latency_failsafe", "");
  std::filesystem::remove_all(failed);
  std::filesystem::copy(dir, failed);
  auto actuator_metrics = vil::artifacts::read_node_metrics(failed + "/vil-actuator.json");
  ASSERT_TRUE(actuator_metrics) << actuator_metrics.error().message;
  for (auto& [name, value] : actuator_metrics.value().counters) {
    if (name == "failsafe_entries") value = 2;
  }
  ASSERT_TRUE(vil::artifacts::write_node_metrics(failed + "/vil-actuator.json", actuator_metrics.value()));
  const auto again =
      vil::test::run_command("/usr/bin/python3 " + std::string(VIL_DEPLOY_DIR) + "/tools/latency_report.py " + failed +
                                 " --json " + failed + "/again.json --png " + failed + "/again.png",
                             120);
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_EQ(read_json(failed + "/again.json").at("actuator_failsafe_entries").get<int>(), 2);
  EXPECT_NE(again.output.find("warning: the actuator unit failed safe 2 time(s)"), std::string::npos) << again.output;
  const json* actuation = entry_named(report["chains"], "chain", "sensor_to_actuation");
  const json* to_command = entry_named(report["chains"], "chain", "sensor_to_command");
  ASSERT_NE(actuation, nullptr);
  ASSERT_NE(to_command, nullptr);
  EXPECT_GT(actuation->at("p99_us").get<double>(), 0.0);
  EXPECT_LT(actuation->at("p99_us").get<double>(), 1e6) << "a chain longer than a second is a broken measurement";
  // The MPC runs on vehicle/state's arrival and the actuator unit actuates
  // actuation_offset_s into the same period: the chain's median is that
  // offset, not the actuator's period (10 ms) as when both ran on their clocks.
  const double offset_us = actuation_offset_s() * 1e6;
  EXPECT_GE(actuation->at("p50_us").get<double>(), 0.95 * offset_us);
  EXPECT_LT(actuation->at("p50_us").get<double>(), offset_us + 2500.0);
  EXPECT_LT(to_command->at("p50_us").get<double>(), offset_us) << "commands miss their period";
  EXPECT_GT(baselines.at("dds_round_trip").at("count").get<double>(), 100.0) << "ping-pong baseline";
  EXPECT_GT(baselines.at("cyclictest").at("count").get<double>(), 100.0) << "cyclictest baseline";
  // cyclictest's measure, the start lateness, is set against it too: one figure per period.
  const json* actuator_loop = nullptr;
  for (const auto& l : report.at("loops")) {
    if (l.at("process") == "vil-actuator" && l.at("loop") == "actuator") actuator_loop = &l;
  }
  ASSERT_NE(actuator_loop, nullptr);
  EXPECT_TRUE(actuator_loop->contains("cyclictest_p99_us")) << "actuator loop set against cyclictest";
  ASSERT_TRUE(actuator_loop->contains("lateness")) << actuator_loop->dump().substr(0, 300);
  EXPECT_GT(actuator_loop->at("lateness").at("p99_us").get<double>(), 0.0);
  EXPECT_NE(r.output.find("vil-actuator actuator loop start lateness (cyclictest's own measure)"), std::string::npos)
      << r.output;
  const auto metrics = vil::artifacts::read_node_metrics(dir + "/vil-actuator.json");
  ASSERT_TRUE(metrics) << metrics.error().message;
  const auto& loops = metrics.value().loops;
  const auto loop = std::find_if(loops.begin(), loops.end(), [](const auto& l) { return l.loop == "actuator"; });
  ASSERT_NE(loop, loops.end());
  EXPECT_GT(loop->iterations, 500u) << "10 s at 100 Hz";
  EXPECT_EQ(loop->start_lateness.summary.count, loop->iterations);
  // The goal's ratio: the period jitter against cyclictest's own, from its per-cycle latencies.
  EXPECT_GT(baselines.at("cyclictest_period_jitter").at("count").get<double>(), 100.0);
  const double cyclic_jitter_p99_us = actuator_loop->at("cyclictest_period_jitter_p99_us").get<double>();
  ASSERT_GT(cyclic_jitter_p99_us, 0.0);
  EXPECT_NEAR(actuator_loop->at("ratio_p99").get<double>(),
              actuator_loop->at("p99_us").get<double>() / cyclic_jitter_p99_us, 0.01);
  EXPECT_NE(r.output.find("against cyclictest's wake-up latency p99 (two measures)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("end-to-end chain sensor_to_actuation"), std::string::npos) << r.output;
  ASSERT_TRUE(std::filesystem::exists(dir + "/latency.png"));
  EXPECT_GT(std::filesystem::file_size(dir + "/latency.png"), 10'000U);
}

// --sched-fifo reaches the whole stack and both ends of the ping-pong at the
// priority, and the actuator unit and cyclictest one above; without the
// privilege each process says so.
TEST(Latency, SchedFifoRunsTheStackAndBothBaselinesAtThePriority) {
  const auto dir = vil::test::temp_file("latency_fifo", "");
  std::filesystem::remove_all(dir);
  const auto r = vil::test::run_command(
      vil::test::bin("vil") + " latency --duration-s 8 --baseline-s 3 --domain 94 --sched-fifo 20 --dir " + dir, 120);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("one host, shm, SCHED_FIFO 20"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("(actuator unit and cyclictest 21)"), std::string::npos) << r.output;
  EXPECT_NE(vil::test::read_file(dir + "/cyclictest.json").find("cyclictest -q -v -t1 -p 21 "), std::string::npos);
  const bool permitted = vil::test::may_use_sched_fifo();
  // The twin at the chain's priority too: only its SUMO step's thread runs below (RealtimeThreads).
  for (const char* log : {"vil-twin", "vil-planner", "vil-actuator", "vil-dds-ping", "vil-dds-pong"}) {
    const std::string priority = std::string(log) == "vil-actuator" ? "21" : "20";
    const std::string text = vil::test::read_file(dir + "/" + log + ".log");
    EXPECT_EQ(text.find("realtime.scheduler: SCHED_FIFO priority " + priority) != std::string::npos, !permitted) << log;
    if (std::string(log).rfind("vil-dds-", 0) == 0) continue;  // the baseline logs only a warning
    EXPECT_EQ(text.find("realtime: running SCHED_FIFO priority " + priority) != std::string::npos, permitted) << log;
  }
}

TEST(Latency, AStackProcessThatEndsBeforeTheRunFailsItAndWritesNoReport) {
  // A route of 100 m: the twin ends the run about 10 s in, long before the 60 s asked for.
  const auto scenario = vil::test::write_corridor_1km_scenario(
      "short_route", 120, {"{id: I1, tls: J1, actual: false}", "{id: I2, tls: J2, actual: false}"});
  const auto dir = vil::test::temp_file("latency_early", "");
  std::filesystem::remove_all(dir);
  const auto started = std::chrono::steady_clock::now();
  const auto r = vil::test::run_command(
      vil::test::bin("vil") + " latency --duration-s 60 --domain 92 --scenario " + scenario + " --dir " + dir, 120);
  const double took_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  EXPECT_NE(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("vil-twin ended after"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("no report is written"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir + "/latency.json"));
  EXPECT_LT(took_s, 60.0) << "it waited out the run (and cyclictest) after the twin had gone";
}

namespace {

// --secure measures the same stack twice, unsecured and under DDS Security,
// and sets each topic's figures side by side.
TEST(Latency, WithSecureItMeasuresTheStackUnsecuredThenSecuredAndComparesEachTopic) {
  const auto pki = vil::test::temp_file("latency_pki", "");
  const auto made = vil::test::run_command(
      std::string(VIL_DEPLOY_DIR) + "/security/make_pki.sh " + pki + " " + vil::test::bin("vil"), 60);
  ASSERT_EQ(made.exit_code, 0) << made.output;
  const auto dir = vil::test::temp_file("latency_secure", "");
  const auto r = vil::test::run_command(
      vil::test::bin("vil") + " latency --secure " + pki + " --duration-s 15 --domain 86 --dir " + dir, 200);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("What DDS Security costs, per topic"), std::string::npos) << r.output;
  for (const char* pass : {"plain", "secure"}) {
    EXPECT_TRUE(std::filesystem::exists(dir + "/" + pass + "/latency.json")) << pass;
    const auto log = vil::test::read_file(dir + "/" + pass + "/vil-actuator.log");
    EXPECT_EQ(log.find("DDS Security: authenticated as vil-actuator") != std::string::npos,
              std::string(pass) == "secure")
        << pass << ":\n"
        << log.substr(0, 2000);
  }
  const auto cost = vil::front::read_security_cost(dir + "/security_cost.json");
  ASSERT_TRUE(cost.ok()) << cost.error().message;
  EXPECT_EQ(cost.value().secure_dir, dir + "/secure");
  bool command_row = false;
  for (const auto& row : cost.value().rows) {
    EXPECT_GT(row.plain_samples + row.secure_samples, 0U) << row.process << " " << row.item;
    if (row.process == "vil-actuator" && row.item == "control/command") {
      command_row = true;
      EXPECT_GT(row.plain_samples, 100U);
      EXPECT_GT(row.secure_samples, 100U);
      EXPECT_GT(row.secure_p50_us, 0.0);
    }
  }
  EXPECT_TRUE(command_row) << "no control/command row";
}

}  // namespace
