#pragma once

// `vil experiment --executor slurm`: the experiment's runs as one Slurm job
// array. The submitting `vil experiment` writes DIR/slurm/array.json (the
// runs, each with its `vil run` arguments) and DIR/slurm/task.sh, submits
// the array with sbatch and follows it with squeue; each task is
// `vil experiment-task DIR INDEX`, which takes a free DDS domain on its
// node, runs its `vil run` and writes STEM.task.json. The table is then
// made from the experiment folder as for local runs (a shared file system).

#include <string>
#include <vector>

#include "vil/core/result.hpp"

namespace vil::front {

struct SlurmOptions {
  std::string partition;   // empty: the cluster's default
  std::string time_limit;  // sbatch --time (e.g. 00:30:00); empty: the partition's
  int cpus_per_task = 2;
  std::vector<std::string> sbatch_options;  // passed to sbatch as they are
};

// One run of the array (its index is its place in SlurmArray::tasks).
struct SlurmTask {
  std::string strategy;
  int seed = 0;
  double demand_scale = 1.0;
  std::string stem;
  std::vector<std::string> run_args;  // `vil run ...` without --domain
};

// DIR/slurm/array.json: written by the submitting `vil experiment`, read by
// each task and by --collect and --resume.
struct SlurmArray {
  std::string vil;  // the vil binary every task runs (installed alike on every node, or shared)
  int first_domain = 150;
  int domain_count = 80;
  std::vector<std::string> strategies;  // the experiment's, the first the reference
  std::vector<double> demand_scales;
  int runs = 0, first_seed = 1;
  std::vector<SlurmTask> tasks;
  std::vector<std::string> job_ids;  // every array submitted for it, the last the newest
};

// STEM.task.json: written by `vil experiment-task`, read by the collector.
struct TaskOutcome {
  int exit_code = -1;
  std::string how;  // "exit 0", "signal 9", ...
  double wall_s = 0.0;
  std::string host;
  int domain = -1;
};

std::string slurm_array_path(const std::string& dir);
std::string task_outcome_path(const std::string& stem);
core::Status write_slurm_array(const std::string& dir, const SlurmArray& a);
core::Result<SlurmArray> read_slurm_array(const std::string& dir);
core::Status write_task_outcome(const std::string& stem, const TaskOutcome& o);
core::Result<TaskOutcome> read_task_outcome(const std::string& stem);

// sbatch's --array value for these task indices: ranges where they run on
// ("0-9", "2,5-7").
std::string array_spec(const std::vector<std::size_t>& indices);

// The sbatch command line that submits `indices` of the array in `dir`.
std::vector<std::string> sbatch_args(const SlurmOptions& o, const std::string& dir,
                                     const std::vector<std::size_t>& indices);

// The job id in `sbatch --parsable`'s answer ("123" or "123;cluster").
core::Result<std::string> parse_sbatch_job_id(const std::string& answer);

// Tasks of an array still in the queue, by squeue's state.
struct QueueCounts {
  int pending = 0, running = 0, other = 0;
  int total() const { return pending + running + other; }
};
// From `squeue -h -r -o %T` (one state per task: PENDING, RUNNING, ...).
QueueCounts parse_squeue_states(const std::string& text);

// Submits `indices` of the array in `dir` and waits until none of them is in
// the queue, printing progress (done, failed, running, pending) as it moves.
core::Status submit_and_wait(const SlurmOptions& o, const std::string& dir, SlurmArray& a,
                             const std::vector<std::size_t>& indices);

// `vil experiment-task DIR INDEX`: one task of the array; its run's exit code.
int cmd_experiment_task(const std::string& dir, int index);

}  // namespace vil::front
