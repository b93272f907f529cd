// Integration: `vil latency` runs the stack in real time with its two
// baselines beside it, and writes the report (JSON, PNG) with every figure
// beside its baseline.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <regex>

#include "process_helpers.hpp"

namespace {

double number_after(const std::string& text, const std::string& key) {
  std::smatch m;
  const std::regex re("\"" + key + "\": ?(-?[0-9.]+)");
  return std::regex_search(text, m, re) ? std::stod(m[1]) : -1.0;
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
  const std::string json = vil::test::read_file(dir + "/latency.json");
  ASSERT_FALSE(json.empty());
  // Every topic of the closed loop was measured at its receiver, with a ratio to the DDS baseline.
  for (const char* topic : {"localization", "world/vehicles", "spat", "plan/trajectory", "control/command",
                            "vehicle/state", "actuator/status", "health/heartbeat"}) {
    EXPECT_NE(json.find("\"topic\": \"" + std::string(topic) + "\""), std::string::npos) << topic;
  }
  EXPECT_NE(json.find("\"ratio_p99\""), std::string::npos);
  // A p99 of fewer than 1000 samples, the topic's or its baseline's, is
  // marked: the 1 Hz heartbeat's in 10 s always.
  const std::string topics = json.substr(0, json.find("\"chains\""));
  const std::string few_key = "\"p99_few_samples\": ";
  int marked = 0;
  for (auto at = topics.find("\"topic\": \""); at != std::string::npos; at = topics.find("\"topic\": \"", at + 1)) {
    const std::string entry = topics.substr(at);
    const auto flag = entry.find(few_key);
    ASSERT_NE(flag, std::string::npos) << entry.substr(0, 200);
    const bool few = entry.compare(flag + few_key.size(), 4, "true") == 0;
    const double fewest = std::min(number_after(entry, "count"), number_after(entry, "baseline_count"));
    EXPECT_EQ(few, fewest < 1000.0) << entry.substr(0, 200);
    marked += few ? 1 : 0;
    // Its latency in two parts at Fast DDS's reception, and its baseline's.
    for (const char* parts : {"\"parts\"", "\"baseline_parts\""}) {
      const auto parts_at = entry.find(parts);
      ASSERT_NE(parts_at, std::string::npos) << parts << ": " << entry.substr(0, 600);
      const std::string part = entry.substr(parts_at);
      for (const char* key : {"source_to_reception", "reception_to_take"}) {
        const auto key_at = part.find(key);
        ASSERT_NE(key_at, std::string::npos) << parts << " " << key << ": " << entry.substr(0, 600);
        const double p50_us = number_after(part.substr(key_at), "p50_us");
        EXPECT_GT(p50_us, 0.0) << parts << " " << key << ": " << entry.substr(0, 600);
        EXPECT_LT(p50_us, number_after(entry, "max_us")) << parts << " " << key << ": " << entry.substr(0, 600);
      }
    }
  }
  EXPECT_GE(marked, 3) << "the heartbeat at each of the three processes";
  // The heartbeat is set against the ping-pong's own heartbeat, at the stack's
  // rate: a few samples at each of its two readers in 4 s of baseline, not
  // vehicle/state's hundreds, and none late for a reader that matched last.
  const std::string heartbeat = topics.substr(topics.find("\"topic\": \"health/heartbeat\""));
  EXPECT_GE(number_after(heartbeat, "baseline_count"), 4.0) << heartbeat.substr(0, 300);
  EXPECT_LE(number_after(heartbeat, "baseline_count"), 12.0) << heartbeat.substr(0, 300);
  // What the baseline measured is a figure for the report, not a test: a
  // bound on its p99 from a dozen samples failed on busy machines (110 ms once).
  // The ratio is the topic's p99 over the baseline's, as printed.
  const double baseline_p99_us = number_after(heartbeat, "baseline_p99_us");
  EXPECT_GT(baseline_p99_us, 0.0) << heartbeat.substr(0, 300);
  EXPECT_NEAR(number_after(heartbeat, "ratio_p99"), number_after(heartbeat, "p99_us") / baseline_p99_us, 0.01)
      << heartbeat.substr(0, 300);
  // Like each stack process's, the baseline's heartbeat has two readers in two processes.
  for (const char* reader : {"pong", "listener"}) {
    const std::string metrics = vil::test::read_file(dir + "/vil-dds-" + reader + ".json");
    EXPECT_NE(metrics.find("\"topic\":\"health/heartbeat\""), std::string::npos) << reader << metrics.substr(0, 300);
  }
  const std::string baseline = json.substr(json.find("\"dds_one_way\""));
  const std::string heartbeat_baseline = baseline.substr(baseline.find("\"health/heartbeat\""));
  const std::string readers = heartbeat_baseline.substr(0, heartbeat_baseline.find(']'));
  EXPECT_NE(readers.find("vil-dds-pong"), std::string::npos) << readers;
  EXPECT_NE(readers.find("vil-dds-listener"), std::string::npos) << readers;
  EXPECT_NE(r.output.find("DDS baseline of health/heartbeat: p99"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("* p99 of fewer than 1000 samples"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("where the time goes"), std::string::npos) << r.output;
  // Every ratio to a baseline has its interval from the run's own samples.
  const std::string state = topics.substr(topics.find("\"topic\": \"vehicle/state\""));
  std::smatch interval;
  ASSERT_TRUE(std::regex_search(state, interval,
                                std::regex("\"ratio_p99_interval_95\": \\[\\s*([0-9.]+),\\s*([0-9.]+)\\s*\\]")))
      << state.substr(0, 800);
  EXPECT_GT(std::stod(interval[1]), 0.0) << state.substr(0, 800);
  EXPECT_LE(std::stod(interval[1]), std::stod(interval[2])) << state.substr(0, 800);
  EXPECT_NE(r.output.find("95 % interval: of the ratio, from this run's samples alone"), std::string::npos) << r.output;
  EXPECT_NE(json.find("\"chain\": \"sensor_to_actuation\""), std::string::npos);
  // The report says how often the actuator unit failed safe: as often as its log says it entered FAILSAFE.
  const std::string actuator_log = vil::test::read_file(dir + "/vil-actuator.log");
  int failsafe_lines = 0;
  for (auto at = actuator_log.find("fail-safe: FAILSAFE"); at != std::string::npos;
       at = actuator_log.find("fail-safe: FAILSAFE", at + 1)) {
    ++failsafe_lines;
  }
  EXPECT_EQ(number_after(json, "actuator_failsafe_entries"), failsafe_lines) << actuator_log;
  EXPECT_EQ(r.output.find("warning: the actuator unit failed safe") != std::string::npos, failsafe_lines > 0);
  // The same run's files, as if the actuator unit had failed safe twice: the report warns.
  const auto failed = vil::test::temp_file("latency_failsafe", "");
  std::filesystem::remove_all(failed);
  std::filesystem::copy(dir, failed);
  const std::string counted = vil::test::read_file(failed + "/vil-actuator.json");
  std::ofstream(failed + "/vil-actuator.json")
      << std::regex_replace(counted, std::regex("\"failsafe_entries\":[0-9]+"), "\"failsafe_entries\":2");
  const auto again =
      vil::test::run_command("/usr/bin/python3 " + std::string(VIL_DEPLOY_DIR) + "/tools/latency_report.py " + failed +
                                 " --json " + failed + "/again.json --png " + failed + "/again.png",
                             120);
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_EQ(number_after(vil::test::read_file(failed + "/again.json"), "actuator_failsafe_entries"), 2.0);
  EXPECT_NE(again.output.find("warning: the actuator unit failed safe 2 time(s)"), std::string::npos) << again.output;
  const auto chain_p99_us = number_after(json.substr(json.find("\"chains\"")), "p99_us");
  EXPECT_GT(chain_p99_us, 0.0);
  EXPECT_LT(chain_p99_us, 1e6) << "a chain longer than a second is a broken measurement";
  // The MPC runs on vehicle/state's arrival and the actuator unit actuates
  // actuation_offset_s into the same period: the chain's median is that
  // offset, not the actuator's period (10 ms) as when both ran on their clocks.
  std::smatch offset;
  const std::string actuator_yaml = vil::test::read_file(std::string(VIL_DEPLOY_DIR) + "/config/actuator.yaml");
  ASSERT_TRUE(std::regex_search(actuator_yaml, offset, std::regex("actuation_offset_s: ([0-9.]+)")));
  const double offset_us = std::stod(offset[1]) * 1e6;
  const std::string chains = json.substr(json.find("\"chains\""));
  const auto chain_p50_us = number_after(chains.substr(chains.find("\"chain\": \"sensor_to_actuation\"")), "p50_us");
  EXPECT_GE(chain_p50_us, 0.95 * offset_us);
  EXPECT_LT(chain_p50_us, offset_us + 2500.0);
  const auto to_command = chains.find("\"chain\": \"sensor_to_command\"");
  ASSERT_NE(to_command, std::string::npos);
  EXPECT_LT(number_after(chains.substr(to_command), "p50_us"), offset_us) << "commands miss their period";
  EXPECT_GT(number_after(json.substr(json.find("\"dds_round_trip\"")), "count"), 100.0) << "ping-pong baseline";
  EXPECT_GT(number_after(json.substr(json.find("\"cyclictest\"")), "count"), 100.0) << "cyclictest baseline";
  EXPECT_NE(json.find("\"cyclictest_p99_us\""), std::string::npos) << "actuator loop set against cyclictest";
  // cyclictest's measure, the start lateness, is set against it too: one figure per period.
  const std::string loops = json.substr(json.find("\"loops\""));
  const std::string actuator_loop = loops.substr(loops.find("\"loop\": \"actuator\""));
  const auto lateness = actuator_loop.find("\"lateness\"");
  ASSERT_NE(lateness, std::string::npos) << actuator_loop.substr(0, 300);
  EXPECT_GT(number_after(actuator_loop.substr(lateness), "p99_us"), 0.0);
  EXPECT_NE(r.output.find("vil-actuator actuator loop start lateness (cyclictest's own measure)"), std::string::npos)
      << r.output;
  const std::string metrics = vil::test::read_file(dir + "/vil-actuator.json");
  const std::string actuator_metrics = metrics.substr(metrics.find("{\"loop\":\"actuator\""));
  const auto iterations = number_after(actuator_metrics, "iterations");
  EXPECT_GT(iterations, 500.0) << "10 s at 100 Hz";
  const std::string late_metrics = actuator_metrics.substr(actuator_metrics.find("\"start_lateness\""));
  EXPECT_EQ(number_after(late_metrics, "count"), iterations);
  // The goal's ratio: the period jitter against cyclictest's own, from its per-cycle latencies.
  const std::string cyclic_jitter = json.substr(json.find("\"cyclictest_period_jitter\": {"));
  EXPECT_GT(number_after(cyclic_jitter, "count"), 100.0);
  const double cyclic_jitter_p99_us = number_after(actuator_loop, "cyclictest_period_jitter_p99_us");
  ASSERT_GT(cyclic_jitter_p99_us, 0.0);
  EXPECT_NEAR(number_after(actuator_loop, "ratio_p99"), number_after(actuator_loop, "p99_us") / cyclic_jitter_p99_us,
              0.01);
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
