// Integration: `vil experiment` on the short scenario, one seed per
// strategy: every run completes and is measured from its recording, the
// same seeds give the same table (lockstep), and the report opens in a
// real browser (headless Chromium) with every figure loaded.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>

#include "experiment_table.hpp"
#include "process_helpers.hpp"

using vil::test::bin;

namespace {

struct Ran {
  vil::test::CommandResult command;
  std::string json;  // the table's path
};

// The tests of this file may run at once: each experiment has DDS domains of its own.
Ran experiment(const std::string& tag, int first_domain, const std::string& extra = "") {
  const auto dir = vil::test::temp_file(tag, "");
  const auto json = dir + ".json";
  const auto r = vil::test::run_command(bin("vil") + " experiment --scenario scenarios/short.yaml --runs 1 " +
                                        "--duration-s 30 --first-domain " + std::to_string(first_domain) +
                                        " --record " + dir + " --json " + json + " " + extra);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("vs baseline: MPGe"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("x real time"), std::string::npos) << r.output;
  return {r, json};
}

vil::front::ExperimentTable table(const std::string& json) {
  auto t = vil::front::read_experiment_table(json);
  EXPECT_TRUE(t.ok()) << (t.ok() ? "" : t.error().message);
  return t.ok() ? t.value() : vil::front::ExperimentTable{};
}

// The measured figures of every run, without what differs between repeats (the wall time).
nlohmann::json figures(const std::string& json) {
  auto j = nlohmann::json::parse(vil::test::read_file(json));
  for (auto& run : j.at("runs")) run.erase("wall_s");
  return j;
}

// How many vehicles world/vehicles showed the ego over a recorded run.
std::size_t vehicles_seen(const std::string& db) {
  const auto dump = vil::test::run_command(bin("vil") + " dump " + db + " --topic world/vehicles");
  EXPECT_EQ(dump.exit_code, 0) << dump.output;
  std::set<std::string> ids;
  std::istringstream lines(dump.output);
  for (std::string line; std::getline(lines, line);) {
    if (line.empty() || line.front() != '{') continue;
    const auto sample = nlohmann::json::parse(line);
    for (const auto& v : sample.at("data").at("vehicles")) ids.insert(v.at("id").get<std::string>());
  }
  EXPECT_FALSE(ids.empty()) << db << ": " << dump.output.substr(0, 300);
  return ids.size();
}

}  // namespace

TEST(Experiment, BothStrategiesAreRunMeasuredAndReproducible) {
  const auto first = experiment("experiment_a", 128);
  const auto t = table(first.json);
  ASSERT_EQ(t.runs.size(), 2U);
  EXPECT_EQ(t.runs[0].strategy, "baseline");
  EXPECT_EQ(t.runs[1].strategy, "proposed");
  for (const auto& run : t.runs) {
    EXPECT_GT(run.distance_m, 150.0) << run.stem;  // 30 s from 10 m/s on an open corridor
    EXPECT_GT(run.energy_kwh, 0.0) << run.stem;
    EXPECT_GT(run.mpge, 5.0) << run.stem;
    EXPECT_LT(run.mpge, 200.0) << run.stem;
    EXPECT_EQ(run.ego_collisions, 0) << run.stem;
    EXPECT_EQ(run.failsafe_activations, 0) << run.stem;
    int by_cause = 0;
    for (const auto& [cause, n] : run.stops_by_cause) by_cause += n;
    EXPECT_EQ(by_cause, run.full_stops) << "every full stop has one cause";
    EXPECT_EQ(run.stops.size(), static_cast<std::size_t>(run.full_stops));
    int ended = 0;
    for (const auto& [outcome, n] : run.lane_change_outcomes) ended += n;
    EXPECT_EQ(ended, run.lane_change_requests) << "every lane-change request has one outcome";
    EXPECT_EQ(run.lane_change_outcomes.size(), 5U);
  }
  EXPECT_EQ(figures(experiment("experiment_b", 132).json), figures(first.json)) << "the same seeds gave another table";
}

// Demand as an axis: every strategy at each scale on the same seeds, a
// table, a seed-by-seed comparison with its interval and the stop causes per
// scale, the scale's runs in files of their own, and a thinner traffic at
// the lower scale (SUMO's --scale drops vehicles; never the ego).
TEST(Experiment, DemandScalesRunEveryStrategyAtEachScaleOnTheSameSeeds) {
  const auto ran = experiment("experiment_demand", 140, "--demand-scale 0.3,1 --no-report");
  const auto t = table(ran.json);
  EXPECT_EQ(t.demand_scales, (std::vector<double>{0.3, 1.0}));
  ASSERT_EQ(t.runs.size(), 4U);
  for (const auto& run : t.runs) {
    EXPECT_TRUE(run.error.empty()) << run.stem << ": " << run.error;
    EXPECT_GT(run.distance_m, 150.0) << run.stem;
    EXPECT_EQ(run.ego_collisions, 0) << run.stem;
    EXPECT_EQ(run.seed, 1);
  }
  EXPECT_EQ(t.runs[0].stem, "baseline-scale0.3-seed1");
  EXPECT_EQ(t.runs[0].demand_scale, 0.3);
  EXPECT_EQ(t.runs[3].stem, "proposed-seed1");
  std::size_t paired_at_low = 0;
  for (const auto& p : t.paired) {
    paired_at_low += p.demand_scale == 0.3 ? 1 : 0;
    EXPECT_LE(p.interval_95_low, p.mean);
    EXPECT_GE(p.interval_95_high, p.mean);
  }
  EXPECT_EQ(paired_at_low, 3U) << "MPGe, stops and time against the baseline at 0.3";
  const auto& out = ran.command.output;
  EXPECT_NE(out.find("=== demand scale 0.3 ==="), std::string::npos) << out;
  EXPECT_NE(out.find("=== demand scale 1 ==="), std::string::npos) << out;
  EXPECT_NE(out.find("full stops by cause"), std::string::npos) << out;
  EXPECT_NE(out.find("[95 % bootstrap interval]"), std::string::npos) << out;
  // The twin was told: its summary says the scale, and the ego met fewer vehicles than at full demand.
  const auto dir = ran.json.substr(0, ran.json.size() - 5);
  EXPECT_NE(vil::test::read_file(dir + "/baseline-scale0.3-seed1.json").find("\"demand_scale\":0.3"),
            std::string::npos);
  EXPECT_LT(vehicles_seen(dir + "/baseline-scale0.3-seed1.db"), vehicles_seen(dir + "/baseline-seed1.db"));
}

TEST(Experiment, ADemandScaleOutOfRangeOrTwiceIsRefused) {
  auto r = vil::test::run_command(bin("vil") + " experiment --demand-scale 0.6,9 --no-report");
  EXPECT_NE(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("--demand-scale"), std::string::npos) << r.output;
  r = vil::test::run_command(bin("vil") + " experiment --demand-scale 0.6,0.6 --no-report");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--demand-scale: scale 0.6 is listed twice"), std::string::npos) << r.output;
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
  const auto t = table(dir + ".json");
  ASSERT_EQ(t.runs.size(), 2U);
  const auto &baseline = t.runs[0], &proposed = t.runs[1];
  constexpr double kStopLineFromStartM = 412.8 - 150.0;
  EXPECT_EQ(baseline.full_stops, 1);
  EXPECT_EQ(baseline.lane_changes, 0);
  EXPECT_LT(baseline.distance_m, kStopLineFromStartM) << "the baseline waits at the red";
  ASSERT_EQ(baseline.stops.size(), 1U);
  EXPECT_EQ(proposed.full_stops, 0);
  // Out around the truck, and (keep_right) back in the right lane once past it.
  EXPECT_GE(proposed.lane_changes, 1);
  EXPECT_GE(proposed.lane_change_outcomes.at("completed"), 1) << "the change out around the truck was counted";
  EXPECT_EQ(baseline.lane_change_requests, 0) << "the baseline has no lane selector";
  EXPECT_GT(proposed.distance_m, kStopLineFromStartM + 100.0) << "the proposed strategy passed";
  // Seed by seed, the stop the proposed strategy saved.
  const auto stops = std::find_if(t.paired.begin(), t.paired.end(),
                                  [](const vil::front::PairedRecord& p) { return p.figure == "full_stops"; });
  ASSERT_NE(stops, t.paired.end());
  EXPECT_EQ(stops->strategy, "proposed");
  EXPECT_EQ(stops->seeds, 1U);
  EXPECT_EQ(stops->mean, -1.0);
  EXPECT_EQ(stops->better, 1U);
  EXPECT_EQ(stops->interval_95_low, -1.0);
  EXPECT_EQ(stops->interval_95_high, -1.0);
  EXPECT_NE(r.output.find("-1.0 ± 0.0 stops [-1.0, -1.0] (better on 1 of 1, worse on 0)"), std::string::npos)
      << r.output;
  for (const auto& run : t.runs) {
    EXPECT_EQ(run.ego_collisions, 0) << run.stem;
    EXPECT_EQ(run.failsafe_activations, 0) << run.stem;
  }
}

// scenarios/case_gap_behind.yaml: the slow truck ahead, and beside the ego
// two cars at 12 m/s too close together for it. The lane planner's lane
// change goes in behind the second of them and completes. The lane selector
// of the paper asks for it too, but judged at the speed the drop back leaves,
// neither lane passes the light any more, and it calls the change off.
TEST(ExperimentCase, ALaneChangeIntoTheGapBehindMovingCarsCompletes) {
  const auto dir = vil::test::temp_file("experiment_gap", "");
  const auto r = vil::test::run_command(
      bin("vil") +
      " experiment --scenario scenarios/case_gap_behind.yaml --runs 1 --strategies proposed,lane_planner " +
      "--duration-s 45 --first-domain 144 --no-report --record " + dir + " --json " + dir + ".json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto t = table(dir + ".json");
  ASSERT_EQ(t.runs.size(), 2U);
  const auto &proposed = t.runs[0], &planner = t.runs[1];
  EXPECT_GE(planner.lane_changes, 1);
  EXPECT_GE(planner.lane_changes_committed, 1);
  EXPECT_EQ(planner.committed_outcomes.at("completed"), planner.lane_changes_committed)
      << "every lane change started was completed";
  EXPECT_EQ(planner.full_stops, 0) << "past the truck and through the first light's green";
  EXPECT_GE(proposed.lane_change_requests, 1);
  for (const auto& run : t.runs) {
    int ended = 0;
    for (const auto& [outcome, n] : run.lane_change_outcomes) ended += n;
    EXPECT_EQ(ended, run.lane_change_requests) << run.stem;
    EXPECT_EQ(run.ego_collisions, 0) << run.stem;
    EXPECT_EQ(run.failsafe_activations, 0) << run.stem;
  }
}

// Re-measuring a folder without recordings names each missing one, gives no
// figures for a strategy that has none (not a mean of zeros), and fails.
TEST(Experiment, MeasureOnlyWithoutRecordingsSaysSoAndFails) {
  const auto dir = vil::test::temp_file("experiment_empty", "");
  const auto r = vil::test::run_command(bin("vil") + " experiment --runs 1 --measure-only --no-report --record " + dir);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("cannot open recording '" + dir + "/baseline-seed1.db'"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("baseline             no run measured"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("MPGe 0.0"), std::string::npos) << r.output;
}

TEST(Experiment, MeasureOnlyRefusesARecordingInWhichTheEgoNeverDrove) {
  // A run that failed at its start (its processes never matched) leaves a recording without one localization.
  const auto dir = vil::test::temp_file("experiment_never_drove", "");
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  // The recorder alone, as in that run: it never matches its peers either, and keeps what it got.
  const auto rec =
      vil::test::run_command(bin("vil") + " record --domain 139 --duration-s 1 -o " + dir + "/baseline-seed1.db");
  ASSERT_TRUE(std::filesystem::exists(dir + "/baseline-seed1.db")) << rec.output;
  const auto r = vil::test::run_command(bin("vil") + " experiment --runs 1 --measure-only --no-report --record " + dir);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("no localization in " + dir + "/baseline-seed1.db: the run never drove"), std::string::npos)
      << r.output;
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
             "experiment:\n  runs: 1\n  first_seed: 2\n  demand_scale: [1]\n  strategies: [baseline]\n  jobs: 1\n  "
             "cpu_per_run: true\n  "
             "duration_s: 15\n"
             "  first_domain: 136\n  scenario: scenarios/short.yaml\n  executor: local\n"
             "  slurm: {partition: \"\", time_limit: \"\", cpus_per_task: 2, sbatch_options: []}\n  planner_config: " +
                 dir + "/slow_planner.yaml\n");
  const auto r = vil::test::run_command(bin("vil") + " experiment --config " + dir + "/experiment.yaml --record " +
                                        dir + "/runs --json " + dir + "/table.json --no-report");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto t = table(dir + "/table.json");
  ASSERT_EQ(t.runs.size(), 1U) << "one run only";
  EXPECT_EQ(t.runs[0].seed, 2);
  EXPECT_EQ(t.runs[0].strategy, "baseline");
  EXPECT_LT(t.runs[0].distance_m, 110.0);
  EXPECT_EQ(vil::test::read_file(dir + "/runs/planner.yaml"), slow) << "the runs' planner YAML is kept beside them";

  // A flag overrides its key: a planner YAML the planner refuses stops the
  // experiment before its first run, naming the key and the process.
  slow.replace(slow.find("speed_limit_mps: 5.0"), std::string("speed_limit_mps: 5.0").size(), "speed_limit_mps: -1");
  write_text(dir + "/bad_planner.yaml", slow);
  const auto bad = vil::test::run_command(bin("vil") + " experiment --config " + dir + "/experiment.yaml --record " +
                                          dir + "/bad_runs --no-report --planner-config " + dir + "/bad_planner.yaml");
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_NE(bad.output.find("'planner.road.speed_limit_mps': value -1 is out of range"), std::string::npos)
      << bad.output;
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

// A real network: `vil experiment` unchanged on Via Andrea Costa, its curves
// known to the planner through map/route. The car completes the route in its
// lane (the tracking's lateral error on the curves within 0.3 m at p99) with
// no fail-safe activation.
TEST(ExperimentRealNetwork, TheBaselineDrivesViaAndreaCostaInItsLane) {
  // The real networks live beside the repository (../shared/maps), as the J2735 vectors do.
  if (!std::filesystem::exists(std::string(VIL_DEPLOY_DIR) +
                               "/../../shared/maps/bologna_acosta/acosta_buslanes.net.xml")) {
    GTEST_SKIP() << "no ../shared/maps/bologna_acosta beside the repository";
  }

  const auto dir = vil::test::temp_file("experiment_bologna", "");
  const auto r = vil::test::run_command(bin("vil") + " experiment --scenario scenarios/bologna_acosta.yaml --runs 1 " +
                                        "--strategies baseline --first-domain 131 --record " + dir + " --json " + dir +
                                        ".json --no-report");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("e_y p99"), std::string::npos) << r.output;
  const auto t = table(dir + ".json");
  ASSERT_EQ(t.runs.size(), 1U);
  const auto& run = t.runs[0];
  EXPECT_TRUE(run.route_complete) << r.output;
  EXPECT_GT(run.distance_m, 1100.0);
  EXPECT_EQ(run.failsafe_activations, 0);
  EXPECT_EQ(run.emergency_stop_plans, 0);
  EXPECT_GE(run.lateral_error_p99_m, 0.0);
  EXPECT_LE(run.lateral_error_p99_m, 0.3);
}

// make_corridor.py's S-bend: the same measure on a synthetic curve.
TEST(ExperimentRealNetwork, TheProposedStrategyDrivesTheSBendInItsLane) {
  const auto dir = vil::test::temp_file("experiment_sbend", "");
  const auto r = vil::test::run_command(bin("vil") + " experiment --scenario scenarios/sbend.yaml --runs 1 " +
                                        "--strategies proposed --first-domain 133 --record " + dir + " --json " + dir +
                                        ".json --no-report");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto t = table(dir + ".json");
  ASSERT_EQ(t.runs.size(), 1U);
  EXPECT_TRUE(t.runs[0].route_complete) << r.output;
  EXPECT_EQ(t.runs[0].failsafe_activations, 0);
  EXPECT_EQ(t.runs[0].ego_collisions, 0);
  EXPECT_GE(t.runs[0].lateral_error_p99_m, 0.0);
  EXPECT_LE(t.runs[0].lateral_error_p99_m, 0.3);
}
