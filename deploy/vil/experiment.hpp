#pragma once

// `vil experiment`: the paper's experiment. Each strategy is run on the same
// traffic seeds (each run a `vil run` in lockstep with a recording and the
// twin's summary), the figures of every run are computed from its recording,
// and the table per run, the mean and spread per strategy, and the change of
// each strategy against the baseline are printed (and written as JSON), at
// each demand scale asked for.

#include <string>
#include <vector>

#include "slurm_executor.hpp"

namespace vil::front {

struct ExperimentArgs {
  std::string scenario;        // empty: the twin's configured scenario
  std::string planner_config;  // empty: the planner's configured file (config/planner.yaml)
  int runs = 4;
  int first_seed = 1;
  std::vector<std::string> strategies = {"baseline", "proposed"};
  std::vector<double> demand_scales = {1.0};  // SUMO's scale of the scenario's demand; every strategy at each
  std::string dir;                            // recordings, summaries and logs; empty: build/runs/experiment-<time>
  std::string json;                           // also write the table here
  int jobs = 2;                               // runs at once
  bool cpu_per_run = true;                    // each of the `jobs` runs on CPUs of its own (cpus_of_slot)
  int first_domain = 150;                     // runs take free domains of first_domain to first_domain + 79
  double duration_s = 1500.0;
  bool measure_only = false;  // re-measure the runs already in `dir` (same strategies and seeds) without running
  std::string report;         // the HTML report's folder; empty: DIR/report
  bool no_report = false;
  std::string executor = "local";  // local: child processes here; slurm: one Slurm job array
  SlurmOptions slurm;
  // Slurm: assemble the table of the array in this folder (collect), after
  // resubmitting its runs that failed or left no figures (resume).
  std::string collect_dir, resume_dir;
};

int cmd_experiment(const ExperimentArgs& args);

// `vil report DIR`: the HTML page and figures of the experiment recorded in
// `dir` (deploy/tools/experiment_report.py), into `out` (default DIR/report).
int cmd_report(const std::string& dir, const std::string& out, const std::string& command);

}  // namespace vil::front
