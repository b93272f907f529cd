// Integration: `vil experiment` on the short scenario, one seed per
// strategy: every run completes and is measured from its recording, the
// same seeds give the same table (lockstep), and the report opens in a
// real browser (headless Chromium) with every figure loaded.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>

#include "process_helpers.hpp"

using vil::test::bin;

namespace {

// The tests of this file may run at once: each experiment has DDS domains of its own.
std::string experiment(const std::string& tag, int first_domain) {
  const auto dir = vil::test::temp_file(tag, "");
  const auto json = dir + ".json";
  const auto r = vil::test::run_command(bin("vil") + " experiment --scenario scenarios/short.yaml --runs 1 " +
                                        "--duration-s 30 --first-domain " + std::to_string(first_domain) +
                                        " --record " + dir + " --json " + json);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("vs baseline: MPGe"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("x real time"), std::string::npos) << r.output;
  return vil::test::read_file(json);
}

// The measured figures of every run, without what differs between repeats (wall time, paths).
std::string figures(const std::string& json) {
  std::string out = std::regex_replace(json, std::regex("\"wall_s\":[0-9.]+,"), "");
  return std::regex_replace(out, std::regex("\"recording\":\"[^\"]*\","), "");
}

double number(const std::string& json, const std::string& key, int nth) {
  const std::regex re("\"" + key + "\":(-?[0-9.e+-]+)");
  auto it = std::sregex_iterator(json.begin(), json.end(), re);
  for (int i = 0; i < nth && it != std::sregex_iterator(); ++i) ++it;
  return it == std::sregex_iterator() ? -1e9 : std::stod((*it)[1]);
}

}  // namespace

TEST(Experiment, BothStrategiesAreRunMeasuredAndReproducible) {
  const auto first = experiment("experiment_a", 128);
  ASSERT_NE(first.find("\"strategy\":\"baseline\""), std::string::npos) << first;
  ASSERT_NE(first.find("\"strategy\":\"proposed\""), std::string::npos) << first;
  for (int run = 0; run < 2; ++run) {
    EXPECT_GT(number(first, "distance_m", run), 150.0) << first;  // 30 s from 10 m/s on an open corridor
    EXPECT_GT(number(first, "energy_kwh", run), 0.0) << first;
    EXPECT_GT(number(first, "mpge", run), 5.0) << first;
    EXPECT_LT(number(first, "mpge", run), 200.0) << first;
    EXPECT_EQ(number(first, "ego_collisions", run), 0.0) << first;
    EXPECT_EQ(number(first, "failsafe_activations", run), 0.0) << first;
  }
  EXPECT_EQ(figures(experiment("experiment_b", 132)), figures(first)) << "the same seeds gave another table";
}

namespace {

// What the report page's own check says once Chromium has loaded it.
std::string figure_check(const std::string& page) {
  const auto r = vil::test::run_command(
      "chromium --headless --no-sandbox --disable-gpu --dump-dom file://" + page + " 2>/dev/null", 60);
  EXPECT_EQ(r.exit_code, 0) << "chromium (Debian's chromium, installed by deploy/setup.sh): " << r.output;
  std::smatch m;
  return std::regex_search(r.output, m, std::regex("id=\"figure-check\" class=\"(good|bad)\">([^<]*)<"))
             ? std::string(m[1]) + ": " + std::string(m[2])
             : "no figure check in the page: " + r.output.substr(0, 400);
}

}  // namespace

TEST(ExperimentReport, OpensInChromiumWithEveryFigureLoaded) {
  const auto dir = vil::test::temp_file("experiment_report", "");
  const auto report = dir + "/report";
  // The run folder's parent does not exist yet either: the experiment makes both.
  const auto r =
      vil::test::run_command(bin("vil") + " experiment --scenario scenarios/short.yaml --runs 1 " +
                             "--duration-s 30 --first-domain 120 --record " + dir + "/runs --report " + report);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto page = vil::test::read_file(report + "/index.html");
  for (const char* figure :
       {"mpge.png", "time_space.png", "speed_distance.png", "energy_distance.png", "lane_distance.png"}) {
    EXPECT_NE(page.find(std::string("src='") + figure + "'"), std::string::npos) << figure;
    EXPECT_GT(std::filesystem::file_size(report + "/" + figure), 10'000U) << figure;
  }
  EXPECT_NE(page.find("<td>baseline</td>"), std::string::npos);
  EXPECT_NE(page.find("<td>proposed</td>"), std::string::npos);
  EXPECT_NE(page.find("<tr><td>proposed</td><td>baseline</td><td>"), std::string::npos)
      << "the seed-by-seed table against the baseline";
  EXPECT_EQ(figure_check(report + "/index.html"), "good: figures loaded: 5 of 5");
  // The check is the browser's: a figure gone from disk is reported by name.
  std::filesystem::remove(report + "/lane_distance.png");
  EXPECT_EQ(figure_check(report + "/index.html"), "bad: figures loaded: 4 of 5 (missing: lane_distance.png)");
}

// The short case of issue 7 (scenarios/case_slow_truck.yaml): a truck at
// 6 m/s ahead in the right lane would bring the ego to the first light
// (stop line at 412.8 m, the ego from 150 m) after its green.
TEST(ExperimentCase, BaselineStopsBehindTheSlowTruckProposedChangesLaneAndPassesTheLight) {
  const auto dir = vil::test::temp_file("experiment_case", "");
  const auto r =
      vil::test::run_command(bin("vil") + " experiment --scenario scenarios/case_slow_truck.yaml --runs 1 " +
                             "--duration-s 45 --first-domain 124 --record " + dir + " --json " + dir + ".json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto json = vil::test::read_file(dir + ".json");
  constexpr int kBaseline = 0, kProposed = 1;
  constexpr double kStopLineFromStartM = 412.8 - 150.0;
  EXPECT_EQ(number(json, "full_stops", kBaseline), 1.0) << json;
  EXPECT_EQ(number(json, "lane_changes", kBaseline), 0.0) << json;
  EXPECT_LT(number(json, "distance_m", kBaseline), kStopLineFromStartM) << "the baseline waits at the red";
  EXPECT_EQ(number(json, "full_stops", kProposed), 0.0) << json;
  // Out around the truck, and (keep_right) back in the right lane once past it.
  EXPECT_GE(number(json, "lane_changes", kProposed), 1.0) << json;
  EXPECT_GT(number(json, "distance_m", kProposed), kStopLineFromStartM + 100.0) << "the proposed strategy passed";
  // Seed by seed, the stop the proposed strategy saved.
  EXPECT_NE(json.find("{\"strategy\":\"proposed\",\"reference\":\"baseline\",\"figure\":\"full_stops\","
                      "\"seeds\":1,\"mean\":-1,\"sd\":0,\"better\":1,\"worse\":0}"),
            std::string::npos)
      << json;
  EXPECT_NE(r.output.find("-1.0 ± 0.0 stops (better on 1 of 1, worse on 0)"), std::string::npos) << r.output;
  for (int run : {kBaseline, kProposed}) {
    EXPECT_EQ(number(json, "ego_collisions", run), 0.0) << json;
    EXPECT_EQ(number(json, "failsafe_activations", run), 0.0) << json;
  }
}

// Re-measuring a folder without recordings names each missing one, gives no
// figures for a strategy that has none (not a mean of zeros), and fails.
TEST(Experiment, MeasureOnlyWithoutRecordingsSaysSoAndFails) {
  const auto dir = vil::test::temp_file("experiment_empty", "");
  const auto r = vil::test::run_command(bin("vil") + " experiment --runs 1 --measure-only --no-report --record " + dir);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("cannot open recording '" + dir + "/baseline-seed1.db'"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("baseline       no run measured"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("MPGe 0.0"), std::string::npos) << r.output;
}

namespace {

void write_text(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
}

}  // namespace

// The experiment's YAML sets the runs and seeds, and its planner YAML the
// planner of every run: here a 5 m/s speed limit that holds the ego (from
// 10 m/s) well short of the 150 m it drives in 15 s with the shipped file.
TEST(ExperimentConfig, TheExperimentsYamlSetsTheRunsAndItsPlannerYamlReachesEveryRun) {
  const auto dir = vil::test::temp_file("experiment_config", "");
  std::filesystem::create_directories(dir);
  const auto shipped = vil::test::read_file(std::string(VIL_DEPLOY_DIR) + "/config/planner.yaml");
  const auto limit = shipped.find("speed_limit_mps: 13.9");
  ASSERT_NE(limit, std::string::npos);
  auto slow = shipped;
  slow.replace(limit, std::string("speed_limit_mps: 13.9").size(), "speed_limit_mps: 5.0");
  write_text(dir + "/slow_planner.yaml", slow);
  write_text(dir + "/experiment.yaml",
             "experiment:\n  runs: 1\n  first_seed: 2\n  strategies: [baseline]\n  jobs: 1\n  cpu_per_run: true\n  "
             "duration_s: 15\n"
             "  first_domain: 136\n  scenario: scenarios/short.yaml\n  planner_config: " +
                 dir + "/slow_planner.yaml\n");
  const auto r = vil::test::run_command(bin("vil") + " experiment --config " + dir + "/experiment.yaml --record " +
                                        dir + "/runs --json " + dir + "/table.json --no-report");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto json = vil::test::read_file(dir + "/table.json");
  EXPECT_EQ(number(json, "seed", 0), 2.0) << json;
  EXPECT_EQ(number(json, "seed", 1), -1e9) << "one run only: " << json;
  EXPECT_EQ(json.find("\"strategy\":\"proposed\""), std::string::npos) << json;
  EXPECT_LT(number(json, "distance_m", 0), 110.0) << json;
  EXPECT_EQ(vil::test::read_file(dir + "/runs/planner.yaml"), slow) << "the runs' planner YAML is kept beside them";

  // A flag overrides its key: a planner YAML the planner refuses stops the
  // experiment before its first run, naming the key and the process.
  slow.replace(slow.find("speed_limit_mps: 5.0"), std::string("speed_limit_mps: 5.0").size(), "speed_limit_mps: -1");
  write_text(dir + "/bad_planner.yaml", slow);
  const auto bad = vil::test::run_command(bin("vil") + " experiment --config " + dir + "/experiment.yaml --record " +
                                          dir + "/bad_runs --no-report --planner-config " + dir + "/bad_planner.yaml");
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_NE(bad.output.find("'planner.speed_limit_mps': value -1 is out of range"), std::string::npos) << bad.output;
  EXPECT_NE(bad.output.find("vil-planner refused its configuration"), std::string::npos) << bad.output;
  EXPECT_NE(bad.output.find("no run started"), std::string::npos) << bad.output;
  EXPECT_FALSE(std::filesystem::exists(dir + "/bad_runs/baseline-seed2.log")) << "no run was started";
}

// A scenario whose network was never built stops the experiment before its
// first run: the twin names the field and the file it looked for.
TEST(ExperimentConfig, AScenarioWithoutItsNetworkStopsTheExperimentBeforeAnyRun) {
  const auto dir = vil::test::temp_file("experiment_no_network", "");
  std::filesystem::create_directories(dir);
  auto scenario = vil::test::read_file(std::string(VIL_DEPLOY_DIR) + "/scenarios/short.yaml");
  const auto network = scenario.find("network: corridor_1km");
  ASSERT_NE(network, std::string::npos) << scenario;
  scenario.replace(network, std::string("network: corridor_1km").size(), "network: corridor_nowhere");
  write_text(dir + "/scenario.yaml", scenario);
  const auto r = vil::test::run_command(bin("vil") + " experiment --runs 1 --no-report --first-domain 137 --scenario " +
                                        dir + "/scenario.yaml --record " + dir + "/runs");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("network: 'corridor_nowhere' has no built network"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("corridor_nowhere/corridor.net.xml"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("vil-twin refused its configuration"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir + "/runs/baseline-seed1.log")) << "no run was started";
}
