// Integration: `vil experiment --executor slurm` on a real one-node Slurm
// cluster (munged, slurmctld and slurmd of Debian, started for the test by
// tests/support/one_node_slurm.sh and stopped after it, also on failure):
// the short scenario's table through the job array equals the local one row
// for row, --collect makes it again from the folder, and a task whose run
// fails is reported with its log while the rest of the table is made.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "process_helpers.hpp"

using vil::test::bin;

namespace {

const std::string kCluster = std::string(VIL_TESTS_DIR) + "/support/one_node_slurm.sh";

std::string experiment_command(const std::string& dir, const std::string& extra) {
  return bin("vil") + " experiment --scenario scenarios/short.yaml --runs 2 --strategies baseline,proposed " +
         "--duration-s 20 --no-report --record " + dir + " --json " + dir + ".json " + extra;
}

// The table's runs and paired differences, without what differs between repeats and folders.
nlohmann::json figures(const std::string& json) {
  auto j = nlohmann::json::parse(vil::test::read_file(json));
  for (auto& run : j.at("runs")) {
    run.erase("wall_s");
    run.erase("stem");
  }
  return j;
}

class SlurmExperiment : public ::testing::Test {
 protected:
  void SetUp() override {
    cluster_ = vil::test::temp_file("slurm_cluster", "");
    std::filesystem::remove_all(cluster_);
    std::filesystem::create_directories(cluster_);
    const auto r = vil::test::run_command(kCluster + " start " + cluster_, 60);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    ASSERT_NE(r.output.find("SLURM_CONF="), std::string::npos) << r.output;
    ::setenv("SLURM_CONF", (cluster_ + "/slurm.conf").c_str(), 1);
  }
  void TearDown() override {
    const auto r = vil::test::run_command(kCluster + " stop " + cluster_, 30);
    EXPECT_EQ(r.exit_code, 0) << r.output;
  }
  std::string cluster_;
};

TEST_F(SlurmExperiment, TheArraysTableEqualsTheLocalOneAndAFailedTaskLeavesTheRest) {
  const auto local = vil::test::temp_file("slurm_local", "");
  const auto slurm = vil::test::temp_file("slurm_array", "");
  std::filesystem::remove_all(local);
  std::filesystem::remove_all(slurm);
  // Generous timeouts: the sanitizer tier runs this too, several times slower.
  const auto l = vil::test::run_command(experiment_command(local, "--jobs 2 --first-domain 40"), 500);
  ASSERT_EQ(l.exit_code, 0) << l.output;
  const auto s =
      vil::test::run_command(experiment_command(slurm, "--executor slurm --cpus-per-task 1 --first-domain 40"), 500);
  ASSERT_EQ(s.exit_code, 0) << s.output;
  EXPECT_NE(s.output.find("Slurm job "), std::string::npos) << s.output;
  EXPECT_NE(s.output.find(": 4 of 4 done (0 failed), 0 running, 0 pending"), std::string::npos) << s.output;
  EXPECT_EQ(figures(slurm + ".json"), figures(local + ".json")) << "the executor changed the figures";

  // Assembled again from the folder alone: the same table.
  const auto c = vil::test::run_command(
      bin("vil") + " experiment --no-report --collect " + slurm + " --json " + slurm + "-collected.json", 120);
  ASSERT_EQ(c.exit_code, 0) << c.output;
  EXPECT_EQ(figures(slurm + "-collected.json"), figures(slurm + ".json"));

  // One run's scenario gone: resubmitted, that task fails, the other three stand.
  auto array = nlohmann::json::parse(vil::test::read_file(slurm + "/slurm/array.json"));
  auto& args = array.at("tasks").at(1).at("run_args");
  for (std::size_t k = 0; k + 1 < args.size(); ++k) {
    if (args[k] == "--scenario") args[k + 1] = "/nonexistent/scenario.yaml";
  }
  const auto stem = array.at("tasks").at(1).at("stem").get<std::string>();
  {
    std::ofstream out(slurm + "/slurm/array.json");
    out << array.dump();
  }
  std::filesystem::remove(stem + ".task.json");
  const auto r = vil::test::run_command(
      bin("vil") + " experiment --no-report --resume " + slurm + " --json " + slurm + "-resumed.json", 120);
  EXPECT_NE(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("resubmitting 1 of 4 runs"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("task 1 (baseline seed 2): vil run: exit"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("see " + stem + ".log"), std::string::npos) << r.output;
  EXPECT_NE(vil::test::read_file(stem + ".log").find("/nonexistent/scenario.yaml"), std::string::npos);
  const auto resumed = figures(slurm + "-resumed.json").at("runs");
  const auto before = figures(slurm + ".json").at("runs");
  ASSERT_EQ(resumed.size(), 4u);
  for (std::size_t i = 0; i < resumed.size(); ++i) {
    if (i == 1) {
      EXPECT_FALSE(resumed[i].at("error").get<std::string>().empty());
    } else {
      EXPECT_EQ(resumed[i], before[i]) << "run " << i;
    }
  }
}

TEST(SlurmExecutor, WithoutSbatchTheExperimentSaysSoAndRunsNothing) {
  const auto dir = vil::test::temp_file("slurm_no_sbatch", "");
  std::filesystem::remove_all(dir);
  const auto r =
      vil::test::run_command("env PATH=/nonexistent " + experiment_command(dir, "--executor slurm --first-domain 44"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("sbatch is not on PATH"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir + "/baseline-seed1.db"));
}

}  // namespace
