// Integration: start-up validation, shutdown and supervision of the real processes.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <thread>

#include "process_helpers.hpp"

using vil::test::bin;
using vil::test::run_command;
using vil::test::write_config;

TEST(ProcessLifecycle, EveryProcessPrintsHelp) {
  for (const char* p : {"vil", "vil-twin", "vil-planner", "vil-actuator", "vil-recorder"}) {
    const auto r = run_command(bin(p) + " --help", 20);
    EXPECT_EQ(r.exit_code, 0) << p << r.output;
    EXPECT_NE(r.output.find("Usage"), std::string::npos) << p;
  }
}

TEST(ProcessLifecycle, ACountOutsideItsRuleIsRefusedNamingTheOptionTheValueAndTheRule) {
  const auto runs = run_command(bin("vil") + " experiment --runs 0", 20);
  EXPECT_NE(runs.exit_code, 0) << runs.output;
  EXPECT_NE(runs.output.find("--runs: 0 is not a positive number"), std::string::npos) << runs.output;
  const auto seed = run_command(bin("vil-twin") + " --seed -2", 20);
  EXPECT_NE(seed.exit_code, 0) << seed.output;
  EXPECT_NE(seed.output.find("--seed: -2 is not zero or a positive number"), std::string::npos) << seed.output;
  const auto duration = run_command(bin("vil-planner") + " --duration-s -1", 20);
  EXPECT_NE(duration.output.find("--duration-s: -1 is not zero or a positive number"), std::string::npos)
      << duration.output;
}

TEST(ProcessLifecycle, UnknownKeyRefusesToStartAndNamesTheKey) {
  const auto cfg =
      write_config("unknown", "planner.yaml", "planner_rate_hz: 1", "planner_rate_hz: 1\n  plannner_gain: 3");
  const auto r = run_command(bin("vil-planner") + " --domain 41 --config " + cfg, 30);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("unknown key 'planner.plannner_gain'"), std::string::npos) << r.output;
}

TEST(ProcessLifecycle, WrongTypeRefusesToStartAndNamesKeyAndValue) {
  const auto cfg = write_config("type", "actuator.yaml", "loop_rate_hz: 100", "loop_rate_hz: fast");
  const auto r = run_command(bin("vil-actuator") + " --domain 42 --config " + cfg, 30);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("'actuator.loop_rate_hz': expected a number, got 'fast'"), std::string::npos) << r.output;
}

TEST(ProcessLifecycle, OutOfRangeRefusesToStartAndNamesKeyAndValue) {
  const auto cfg = write_config("range", "twin.yaml", "spat_rate_hz: 10", "spat_rate_hz: -5");
  const auto r = run_command(bin("vil-twin") + " --domain 43 --config " + cfg, 30);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("'twin.spat_rate_hz': value -5 is out of range"), std::string::npos) << r.output;
}

TEST(ProcessLifecycle, BadScenarioRefusesToStart) {
  const auto scenario = vil::test::temp_file("scenario", ".yaml");
  std::ofstream(scenario) << "name: broken\nroute_length_m: 10\n";
  const auto r = run_command(bin("vil-twin") + " --domain 44 --scenario " + scenario, 30);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("'route_length_m': value 10 is out of range"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("missing key 'network'"), std::string::npos) << r.output;
}

TEST(ProcessLifecycle, ScenarioNamingAnUnknownTrafficLightRefusesToStart) {
  const auto scenario =
      vil::test::write_corridor_1km_scenario("unknown_light", 1000, {"{id: I9, tls: J9, actual: false}"});
  const auto r = run_command(bin("vil-twin") + " --domain 64 --scenario " + scenario, 30);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("intersections: I9"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("J9"), std::string::npos) << r.output;
}

// --check-config reads and validates everything the process would refuse
// before its network and SUMO, then exits: no participant, no recording.
TEST(ProcessLifecycle, CheckConfigValidatesTheShippedConfigurationsWithoutStartingAnything) {
  const auto recording = vil::test::temp_file("check_config", ".db");
  for (const std::string p : {"vil-twin", "vil-planner", "vil-actuator", "vil-recorder"}) {
    const auto r =
        run_command(bin(p) + " --domain 45 --check-config" + (p == "vil-recorder" ? " -o " + recording : ""), 30);
    EXPECT_EQ(r.exit_code, 0) << p << r.output;
    EXPECT_NE(r.output.find("configuration valid (--check-config): nothing started"), std::string::npos) << p;
    EXPECT_EQ(r.output.find("running in"), std::string::npos) << p << ": its runtime started\n" << r.output;
  }
  EXPECT_FALSE(std::ifstream(recording).good()) << "the recorder created its recording";
}

TEST(ProcessLifecycle, CheckConfigRefusesWhatTheRuntimeWouldRefuse) {
  const auto qos = write_config("check_qos", "planner.yaml", "qos_file: qos/vil_qos.xml", "qos_file: /nowhere/qos.xml");
  const auto no_qos = run_command(bin("vil-planner") + " --check-config --config " + qos, 30);
  EXPECT_EQ(no_qos.exit_code, 2) << no_qos.output;
  EXPECT_NE(no_qos.output.find("cannot load the QoS profiles file '/nowhere/qos.xml'"), std::string::npos)
      << no_qos.output;

  const auto empty_pki = vil::test::temp_file("check_pki", "");
  std::filesystem::create_directories(empty_pki);
  const auto no_pki = run_command(bin("vil-actuator") + " --check-config --secure " + empty_pki, 30);
  EXPECT_EQ(no_pki.exit_code, 2) << no_pki.output;
  EXPECT_NE(no_pki.output.find("DDS Security: no " + empty_pki + "/ca.crt"), std::string::npos) << no_pki.output;

  const auto bad_key = write_config("check_key", "actuator.yaml", "loop_rate_hz: 100", "loop_rate_hz: fast");
  const auto key = run_command(bin("vil-actuator") + " --check-config --config " + bad_key, 30);
  EXPECT_EQ(key.exit_code, 2) << key.output;
  EXPECT_NE(key.output.find("'actuator.loop_rate_hz': expected a number, got 'fast'"), std::string::npos) << key.output;
}

// The roadside unit has no DDS runtime; its check covers its own inputs.
TEST(ProcessLifecycle, RoadsideUnitCheckConfigValidatesItsPlanAndLightsWithoutSending) {
  const auto ok = run_command(bin("vil-rsu") + " --check-config", 30);
  EXPECT_EQ(ok.exit_code, 0) << ok.output;
  EXPECT_NE(ok.output.find("configuration valid (--check-config): nothing sent"), std::string::npos) << ok.output;
  EXPECT_EQ(ok.output.find("broadcasting"), std::string::npos) << ok.output;

  const auto light = run_command(bin("vil-rsu") + " --check-config --lights J1,J99", 30);
  EXPECT_EQ(light.exit_code, 2) << light.output;
  EXPECT_NE(light.output.find("rsu.lights: 'J99' is not a light of the signal plan"), std::string::npos)
      << light.output;
  const auto plan = run_command(bin("vil-rsu") + " --check-config --signal-plan /nowhere/plan.yaml", 30);
  EXPECT_EQ(plan.exit_code, 2) << plan.output;
  EXPECT_NE(plan.output.find("/nowhere/plan.yaml"), std::string::npos) << plan.output;
}

// The twin refuses a scenario whose SUMO inputs are missing before it opens
// SUMO, naming the scenario's field and the file.
TEST(ProcessLifecycle, AScenarioWithAMissingSumoInputRefusesToStartNamingTheFieldAndTheFile) {
  auto scenario = vil::test::read_file(std::string(VIL_DEPLOY_DIR) + "/scenarios/short.yaml");
  const auto demand = scenario.find("demand: ");
  ASSERT_NE(demand, std::string::npos) << scenario;
  scenario.insert(demand + std::string("demand: ").size(), "no_");
  const auto path = vil::test::temp_file("scenario_no_demand", ".yaml");
  std::ofstream(path) << scenario;
  for (const std::string check : {" --check-config", ""}) {
    const auto r = run_command(bin("vil-twin") + " --domain 46 --scenario " + path + check, 30);
    EXPECT_EQ(r.exit_code, 2) << check << r.output;
    EXPECT_NE(r.output.find(path + ": demand: no file "), std::string::npos) << check << r.output;
    EXPECT_EQ(r.output.find("SUMO ("), std::string::npos) << "SUMO was opened\n" << r.output;
  }
}

// `vil run --check-config` lets every process of the run check its
// configuration; a refusal names the process, and nothing is started.
TEST(ProcessLifecycle, RunCheckConfigChecksEveryProcessOfTheRun) {
  const auto ok =
      run_command(bin("vil") + " run --check-config --record " + vil::test::temp_file("run_check", ".db"), 60);
  EXPECT_EQ(ok.exit_code, 0) << ok.output;
  EXPECT_NE(ok.output.find("every process's configuration is valid"), std::string::npos) << ok.output;

  const auto bad = write_config("run_check", "planner.yaml", "control_rate_hz: 20", "control_rate_hz: 0");
  const auto refused = run_command(bin("vil") + " run --planner-config " + bad, 60);
  EXPECT_EQ(refused.exit_code, 2) << refused.output;
  EXPECT_NE(refused.output.find("'planner.control_rate_hz': value 0 is out of range"), std::string::npos)
      << refused.output;
  EXPECT_NE(refused.output.find("vil-planner refused its configuration"), std::string::npos) << refused.output;
  EXPECT_EQ(refused.output.find("NEVER MATCHED"), std::string::npos) << "the other processes started\n"
                                                                     << refused.output;
}

TEST(ProcessLifecycle, TwinStopsCleanlyWhenSigtermArrivesDuringTheSumoWarmUp) {
  // The default scenario lets traffic settle for 600 simulated seconds before the run.
  const auto log = vil::test::temp_file("sigterm_warmup", ".log");
  const pid_t pid =
      vil::test::spawn({bin("vil-twin"), "--domain", "65", "--mode", "realtime", "--peers", "vil-twin"}, log);
  // Signal once the twin is into the warm-up (SUMO has loaded the scenario),
  // not after a fixed time a loaded machine may not meet.
  ASSERT_TRUE(vil::test::wait_for_text(log, "SUMO warm-up:", 20.0)) << vil::test::read_file(log);
  const auto sent = std::chrono::steady_clock::now();
  kill(pid, SIGTERM);
  const int code = vil::test::wait_exit(pid, 5.0);
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - sent).count();
  EXPECT_EQ(code, 0) << vil::test::read_file(log);
  EXPECT_LT(took, 1.0) << "took " << took << " s to stop";
  EXPECT_EQ(vil::test::read_file(log).find("ego in after"), std::string::npos) << "the warm-up had already ended";
}

// A scenario on a real network (named by path) is checked against SUMO's
// own reading of it at --check-config: a route that names an unknown edge or
// leaves the network, or a file that is not there, is refused by name.
TEST(ProcessLifecycle, ARealNetworkScenarioIsCheckedEdgeByEdgeAtCheckConfig) {
  // The real networks live beside the repository (../shared/maps), as the J2735 vectors do.
  if (!std::filesystem::exists(std::string(VIL_DEPLOY_DIR) +
                               "/../../shared/maps/bologna_acosta/acosta_buslanes.net.xml")) {
    GTEST_SKIP() << "no ../shared/maps/bologna_acosta beside the repository";
  }

  const std::string shipped = std::string(VIL_DEPLOY_DIR) + "/scenarios/bologna_acosta.yaml";
  const auto ok = run_command(bin("vil-twin") + " --check-config --scenario " + shipped, 60);
  EXPECT_EQ(ok.exit_code, 0) << ok.output;
  EXPECT_NE(ok.output.find("configuration valid"), std::string::npos) << ok.output;
  // A copy elsewhere, its relative paths made absolute.
  const auto variant = [&](const std::string& name, const std::string& from, const std::string& to) {
    auto text = vil::test::read_file(shipped);
    const auto replace = [&](const std::string& a, const std::string& b) {
      const auto at = text.find(a);
      EXPECT_NE(at, std::string::npos) << a;
      if (at != std::string::npos) text.replace(at, a.size(), b);
    };
    const std::string scenarios = std::string(VIL_DEPLOY_DIR) + "/scenarios/";
    const auto shared = std::filesystem::weakly_canonical(scenarios + "../../../shared").string();
    while (text.find("../../../shared") != std::string::npos) replace("../../../shared", shared);
    replace("- ego_vtype.add.xml", "- " + scenarios + "ego_vtype.add.xml");
    replace(from, to);
    const auto path = vil::test::temp_file("scenario_" + name, ".yaml");
    std::ofstream(path) << text;
    return run_command(bin("vil-twin") + " --check-config --scenario " + path, 60);
  };
  const auto unknown = variant("unknown_edge", "56b, 77bc", "56b, 77xx");
  EXPECT_NE(unknown.exit_code, 0);
  EXPECT_NE(unknown.output.find("ego.edges[3]: no edge '77xx' in the network"), std::string::npos) << unknown.output;
  const auto leaves = variant("leaves", "56b, 77bc", "56b, 53cd");
  EXPECT_NE(leaves.exit_code, 0);
  EXPECT_NE(leaves.output.find("ego.edges[3]: edge '56b' does not lead into edge '53cd'"), std::string::npos)
      << leaves.output;
  const auto missing = variant("missing", "acosta.rou.xml", "acosta_none.rou.xml");
  EXPECT_NE(missing.exit_code, 0);
  EXPECT_NE(missing.output.find("demand: no file "), std::string::npos) << missing.output;
  EXPECT_NE(missing.output.find("acosta_none.rou.xml"), std::string::npos) << missing.output;
}

TEST(ProcessLifecycle, EachProcessShutsDownCleanlyWithinOneSecondOfSigterm) {
  for (const char* p : {"vil-twin", "vil-planner", "vil-actuator"}) {
    const auto log = vil::test::temp_file(std::string("sigterm_") + p, ".log");
    std::vector<std::string> args{bin(p), "--domain", "45", "--mode", "realtime", "--peers", p};
    if (std::string(p) == "vil-twin") {
      args.insert(args.end(), {"--scenario", std::string(VIL_DEPLOY_DIR) + "/scenarios/short.yaml"});
    }
    const pid_t pid = vil::test::spawn(args, log);
    EXPECT_TRUE(vil::test::wait_for_text(log, "running in realtime mode", 20.0)) << p << vil::test::read_file(log);
    const auto sent = std::chrono::steady_clock::now();
    kill(pid, SIGTERM);
    const int code = vil::test::wait_exit(pid, 5.0);
    const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - sent).count();
    EXPECT_EQ(code, 0) << p << "\n" << vil::test::read_file(log);
    EXPECT_LT(took, 1.0) << p << " took " << took << " s to stop";
    if (code < 0) {
      kill(pid, SIGKILL);
      vil::test::wait_exit(pid, 2.0);
    }
  }
}

TEST(ProcessLifecycle, RealtimeRunCompletesWithEveryPeerMatched) {
  const auto r = run_command(bin("vil") + " run --mode realtime --duration-s 4 --domain 46", 60);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.output.find("NEVER MATCHED"), std::string::npos) << r.output;
  for (const char* p : {"vil-twin", "vil-planner", "vil-actuator"}) {
    EXPECT_NE(r.output.find(std::string(p) + std::string(13 - std::string(p).size() + 1, ' ') + "exit 0"),
              std::string::npos)
        << p << r.output;
  }
  EXPECT_NE(r.output.find("run: completed"), std::string::npos) << r.output;
}

TEST(ProcessLifecycle, RunFailsWhenAProcessDies) {
  const auto log = vil::test::temp_file("dies", ".log");
  const pid_t run =
      vil::test::spawn({bin("vil"), "run", "--mode", "realtime", "--duration-s", "20", "--domain", "47"}, log);
  ASSERT_TRUE(vil::test::wait_for_text(log, "[vil-planner] [info] running in realtime mode", 20.0))
      << vil::test::read_file(log);
  const auto killed = run_command("pkill -9 -f '[v]il-planner --domain 47'", 10);
  EXPECT_EQ(killed.exit_code, 0) << "no vil-planner found to kill";
  const int code = vil::test::wait_exit(run, 15.0);
  const std::string out = vil::test::read_file(log);
  EXPECT_NE(code, 0) << out;
  EXPECT_NE(out.find("vil-planner   killed by signal 9"), std::string::npos) << out;
  if (code < 0) {
    kill(run, SIGKILL);
  }
}

TEST(ProcessLifecycle, ProcessWithoutPeersReportsNeverMatched) {
  // A planner alone in real time runs, but says at exit that its peers never appeared.
  const auto r = run_command(bin("vil-planner") + " --domain 49 --duration-s 2", 30);
  EXPECT_EQ(r.exit_code, 4) << r.output;
  EXPECT_NE(r.output.find("never matched the peers of this run"), std::string::npos) << r.output;
}

TEST(ProcessLifecycle, LockstepFollowerReportsAMissingTimeMaster) {
  // A planner in lockstep with no twin gives up with a clear message instead of hanging.
  const auto cfg = write_config("nomaster", "planner.yaml", "discovery_timeout_s: 20", "discovery_timeout_s: 1");
  const auto cfg2 = cfg + ".2.yaml";
  std::ofstream(cfg2) << std::regex_replace(vil::test::read_file(cfg), std::regex("lockstep_timeout_s: 10"),
                                            "lockstep_timeout_s: 1");
  const auto r = run_command(bin("vil-planner") + " --domain 48 --mode lockstep --config " + cfg2, 30);
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("no clock tick from the time master"), std::string::npos) << r.output;
}

TEST(ProcessLifecycle, StandaloneRecorderRecordsALiveRealtimeDomain) {
  const auto log = vil::test::temp_file("live", ".log");
  const auto db = vil::test::temp_file("live", ".db");
  vil::test::remove_recording(db);
  // The stack outlasts the recorder's 5 s, which under the sanitizers spend up to 3 s on start-up and discovery.
  const pid_t run = vil::test::spawn({bin("vil"), "run", "--mode", "realtime", "--duration-s", "14", "--domain", "50",
                                      "--scenario", std::string(VIL_DEPLOY_DIR) + "/scenarios/short.yaml"},
                                     log);
  ASSERT_TRUE(vil::test::wait_for_text(log, "[vil-planner] [info] running in realtime mode", 20.0))
      << vil::test::read_file(log);
  const auto r = run_command(bin("vil") + " record --domain 50 -o " + db + " --duration-s 5", 30);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(vil::test::wait_exit(run, 30.0), 0) << vil::test::read_file(log);
  const auto dump = run_command(bin("vil") + " dump " + db + " --topic control/command", 30);
  ASSERT_EQ(dump.exit_code, 0) << dump.output;
  // Discovery takes a variable share of the 5 s on a loaded machine, so the
  // count is bounded loosely; what must hold is that nothing was lost.
  std::istringstream lines(dump.output);
  std::string line;
  std::uint64_t previous = 0;
  int samples = 0;
  while (std::getline(lines, line)) {
    const auto at = line.find("\"sequence_number\":");
    ASSERT_NE(at, std::string::npos) << line;
    const std::uint64_t seq = std::stoull(line.substr(at + 18));
    if (previous != 0) {
      EXPECT_EQ(seq, previous + 1) << "gap in the recording";
    }
    previous = seq;
    ++samples;
  }
  EXPECT_GE(samples, 10) << dump.output.substr(0, 400);
  EXPECT_NE(dump.output.find("\"accel_mps2\""), std::string::npos);
  vil::test::remove_recording(db);
}
