// The pure parts of the Slurm executor: the array's task list, the sbatch
// command line, and what sbatch and squeue answer.
#include <gtest/gtest.h>

#include <filesystem>

#include "slurm_executor.hpp"

using namespace vil::front;

TEST(SlurmExecutor, ArraySpecsRunRangesTogether) {
  EXPECT_EQ(array_spec({0, 1, 2, 3}), "0-3");
  EXPECT_EQ(array_spec({2, 5, 6, 7, 9}), "2,5-7,9");
  EXPECT_EQ(array_spec({4}), "4");
}

TEST(SlurmExecutor, TheSbatchLineCarriesTheOptionsAndEndsWithTheTaskScript) {
  SlurmOptions o;
  o.partition = "batch";
  o.time_limit = "00:30:00";
  o.cpus_per_task = 3;
  o.sbatch_options = {"--mem=2G"};
  const auto a = sbatch_args(o, "/shared/exp", {0, 1, 3});
  const std::vector<std::string> expected{"--parsable",
                                          "--job-name=vil-experiment",
                                          "--array=0-1,3",
                                          "--cpus-per-task=3",
                                          "--output=/shared/exp/slurm/task-%a.out",
                                          "--partition=batch",
                                          "--time=00:30:00",
                                          "--mem=2G",
                                          "/shared/exp/slurm/task.sh"};
  EXPECT_EQ(a, expected);
  const auto bare = sbatch_args(SlurmOptions{}, "/d", {0});
  EXPECT_EQ(
      std::count_if(bare.begin(), bare.end(), [](const std::string& s) { return s.rfind("--partition", 0) == 0; }), 0);
  EXPECT_NE(std::find(bare.begin(), bare.end(), "--cpus-per-task=2"), bare.end()) << "two CPUs by default";
}

TEST(SlurmExecutor, TheJobIdIsReadFromSbatchsParsableAnswer) {
  EXPECT_EQ(parse_sbatch_job_id("1234\n").value(), "1234");
  EXPECT_EQ(parse_sbatch_job_id("88;cluster-a\n").value(), "88");
  const auto refused = parse_sbatch_job_id("sbatch: error: invalid partition specified: gpu\n");
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.error().message.find("invalid partition"), std::string::npos);
}

TEST(SlurmExecutor, SqueuesStatesAreCountedPerTask) {
  const auto c = parse_squeue_states("PENDING\nPENDING\nRUNNING\nCOMPLETING\nSUSPENDED\n");
  EXPECT_EQ(c.pending, 2);
  EXPECT_EQ(c.running, 2);
  EXPECT_EQ(c.other, 1);
  EXPECT_EQ(parse_squeue_states("").total(), 0);
}

TEST(SlurmExecutor, TheArrayAndATasksOutcomeReadBackAsWritten) {
  const auto dir = (std::filesystem::temp_directory_path() / "vil_slurm_array_test").string();
  std::filesystem::remove_all(dir);
  SlurmArray a;
  a.vil = "/opt/vil/bin/vil";
  a.strategies = {"baseline", "lane_planner"};
  a.demand_scales = {0.6};
  a.runs = 1;
  a.tasks = {{"baseline", 1, 0.6, dir + "/baseline-scale0.6-seed1", {"run", "--seed", "1"}}};
  a.job_ids = {"17"};
  ASSERT_TRUE(write_slurm_array(dir, a).ok());
  const auto back = read_slurm_array(dir);
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(back.value().tasks.at(0).run_args, a.tasks[0].run_args);
  EXPECT_EQ(back.value().job_ids, a.job_ids);
  EXPECT_DOUBLE_EQ(back.value().demand_scales.at(0), 0.6);
  ASSERT_TRUE(write_task_outcome(a.tasks[0].stem, TaskOutcome{2, "exit 2", 1.5, "node7", 151}).ok());
  const auto o = read_task_outcome(a.tasks[0].stem);
  ASSERT_TRUE(o.ok());
  EXPECT_EQ(o.value().exit_code, 2);
  EXPECT_EQ(o.value().host, "node7");
  EXPECT_FALSE(read_task_outcome(dir + "/missing").ok());
  std::filesystem::remove_all(dir);
}
