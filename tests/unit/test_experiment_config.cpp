// `vil experiment`'s settings from its YAML (issue 7: runs, seeds,
// strategies, scenario and the planner's weights from YAML and flags).
#include <gtest/gtest.h>

#include <string>

#include "experiment_config.hpp"

namespace f = vil::front;
using vil::config::ConfigReader;

namespace {

std::string experiment_yaml(const std::string& strategies, const std::string& runs = "10",
                            const std::string& scales = "[0.4, 1]") {
  return "experiment:\n  runs: " + runs + "\n  first_seed: 5\n  demand_scale: " + scales +
         "\n  strategies: " + strategies +
         "\n  jobs: 1\n  cpu_per_run: false\n  duration_s: 900\n  first_domain: 160\n  scenario: scenarios/short.yaml\n"
         "  planner_config: weights.yaml\n  executor: slurm\n  slurm:\n    partition: batch\n    time_limit: "
         "\"00:20:00\"\n    cpus_per_task: 4\n    sbatch_options: [--mem=2G]\n";
}

vil::core::Status read(const std::string& yaml, f::ExperimentArgs& args) {
  auto file = ConfigReader::from_string(yaml, "exp.yaml");
  return f::read_experiment_config(file, args);
}

}  // namespace

TEST(ExperimentConfig, EveryKeyOfTheFileSetsItsSetting) {
  f::ExperimentArgs args;
  args.dir = "runs";
  ASSERT_TRUE(read(experiment_yaml("[energy_only, proposed]"), args));
  EXPECT_EQ(args.runs, 10);
  EXPECT_EQ(args.first_seed, 5);
  EXPECT_EQ(args.strategies, (std::vector<std::string>{"energy_only", "proposed"}));
  EXPECT_EQ(args.demand_scales, (std::vector<double>{0.4, 1.0}));
  EXPECT_EQ(args.jobs, 1);
  EXPECT_FALSE(args.cpu_per_run);
  EXPECT_DOUBLE_EQ(args.duration_s, 900.0);
  EXPECT_EQ(args.first_domain, 160);
  EXPECT_EQ(args.scenario, "scenarios/short.yaml");
  EXPECT_EQ(args.planner_config, "weights.yaml");
  EXPECT_EQ(args.executor, "slurm");
  EXPECT_EQ(args.slurm.partition, "batch");
  EXPECT_EQ(args.slurm.time_limit, "00:20:00");
  EXPECT_EQ(args.slurm.cpus_per_task, 4);
  EXPECT_EQ(args.slurm.sbatch_options, (std::vector<std::string>{"--mem=2G"}));
  EXPECT_EQ(args.dir, "runs") << "the folders are the flags' alone";
}

TEST(ExperimentConfig, EveryBadKeyIsNamedWithItsValueAtOnce) {
  f::ExperimentArgs args;
  const auto status = read(experiment_yaml("[baseline, fastest]", "0") + "  repeat: 2\n", args);
  ASSERT_FALSE(status);
  const auto& message = status.error().message;
  EXPECT_NE(message.find("exp.yaml"), std::string::npos) << message;
  EXPECT_NE(message.find("'experiment.runs': value 0 is out of range"), std::string::npos) << message;
  EXPECT_NE(message.find("'experiment.strategies[1]': value 'fastest' is not one of"), std::string::npos) << message;
  EXPECT_NE(message.find("unknown key 'experiment.repeat'"), std::string::npos) << message;
}

TEST(ExperimentConfig, AnEmptyStrategyListIsRefused) {
  f::ExperimentArgs args;
  const auto status = read(experiment_yaml("[]"), args);
  ASSERT_FALSE(status);
  EXPECT_NE(status.error().message.find("'experiment.strategies': the list is empty"), std::string::npos)
      << status.error().message;
}

// The shipped file holds the paper's experiment: baseline and proposed on four seeds.
TEST(ExperimentConfig, TheShippedFileIsThePapersExperiment) {
  auto file = ConfigReader::from_file(std::string(VIL_DEPLOY_DIR) + "/config/experiment.yaml");
  ASSERT_TRUE(file) << file.error().message;
  f::ExperimentArgs args;
  ASSERT_TRUE(f::read_experiment_config(file.value(), args));
  EXPECT_EQ(args.runs, 4);
  EXPECT_EQ(args.first_seed, 1);
  EXPECT_EQ(args.strategies, (std::vector<std::string>{"baseline", "proposed"}));
  EXPECT_EQ(args.scenario, "");
  EXPECT_EQ(args.planner_config, "");
  EXPECT_TRUE(args.cpu_per_run);
}

TEST(ExperimentConfig, APathIsAbsoluteOrHereOrUnderDeploy) {
  EXPECT_EQ(vil::config::resolve_config_path("/etc/x.yaml", "/d"), "/etc/x.yaml");
  EXPECT_EQ(vil::config::resolve_config_path("no/such/file.yaml", "/d"), "/d/no/such/file.yaml");
  EXPECT_EQ(vil::config::resolve_config_path("", "/d"), "");
}

TEST(ExperimentConfig, DemandScalesAreInSumosRangeAndEachListedOnce) {
  f::ExperimentArgs args;
  auto status = read(experiment_yaml("[baseline]", "10", "[0.6, 0.01]"), args);
  ASSERT_FALSE(status);
  EXPECT_NE(status.error().message.find("'experiment.demand_scale[1]': value 0.01 is out of range [0.05, 3]"),
            std::string::npos)
      << status.error().message;
  status = read(experiment_yaml("[baseline]", "10", "[0.6, 1, 0.6]"), args);
  ASSERT_FALSE(status);
  EXPECT_NE(status.error().message.find("'experiment.demand_scale': scale 0.6 is listed twice"), std::string::npos)
      << status.error().message;
  status = read(experiment_yaml("[baseline]", "10", "[]"), args);
  ASSERT_FALSE(status);
  EXPECT_NE(status.error().message.find("'experiment.demand_scale': the list is empty"), std::string::npos)
      << status.error().message;
}
