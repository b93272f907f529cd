#pragma once

// The table of `vil experiment` (DIR/experiment.json): the figures of every
// run and each strategy against the reference, seed by seed, at every
// demand scale. Written by `vil experiment`, read by `vil report`
// (deploy/tools/experiment_report.py) and the tests.

#include <map>
#include <string>
#include <vector>

#include "vil/core/result.hpp"

namespace vil::front {

struct EventRecord {  // a full stop or a lane change, where and when
  double t_s = 0.0, s_m = 0.0;
  int lane_index = 0;
};

struct StopRecord {
  double t_s = 0.0, s_m = 0.0;
  int lane_index = 0;
  std::string cause;  // stop_cause_name
  std::string signal, phase;
  int own_lane_ahead = 0, other_lane_passed = 0;
  double green_in_s = -1.0;
};

struct RunRecord {
  std::string strategy;
  int seed = 0;
  double demand_scale = 1.0;
  std::string stem;  // the run's files in the experiment folder: STEM.db, .json, .log, .trace.csv, .signals.csv
  int exit_code = -1;
  double wall_s = 0.0;
  double mpge = 0.0, energy_kwh = 0.0, model_energy_kwh = 0.0;
  int engine_starts = 0, full_stops = 0;
  double travel_time_s = 0.0, distance_m = 0.0;
  int lane_changes = 0;
  double min_gap_m = -1.0, min_gap_ahead_m = -1.0;
  double lateral_error_p99_m = -1.0;  // |e_y| while keeping a lane (RunMetrics)
  int ego_collisions = -1, failsafe_activations = 0, lane_change_failures = 0, emergency_stop_plans = 0;
  std::map<std::string, int> stops_by_cause;  // stop_cause_key -> stops
  int lane_change_requests = 0;
  std::map<std::string, int> lane_change_outcomes;  // kLaneChangeOutcomeKeys -> requests that ended so
  int lane_changes_committed = 0;                   // requests with a lane change started
  std::map<std::string, int> committed_outcomes;    // kLaneChangeOutcomeKeys -> those that ended so
  std::vector<StopRecord> stops;
  std::vector<EventRecord> lane_change_points;
  bool route_complete = false;
  std::string error;  // empty: measured
};

// A strategy against the reference on the seeds both ran at one demand
// scale: the per-seed differences (strategy minus reference).
struct PairedRecord {
  std::string strategy, reference, figure;
  double demand_scale = 1.0;
  std::size_t seeds = 0;
  double mean = 0.0, sd = 0.0;
  double interval_95_low = 0.0, interval_95_high = 0.0;  // bootstrap interval of the mean
  std::size_t better = 0, worse = 0;
};

struct ExperimentTable {
  std::vector<std::string> strategies;  // the first is the reference
  std::vector<double> demand_scales;
  std::vector<RunRecord> runs;
  std::vector<PairedRecord> paired;
};

core::Status write_experiment_table(const std::string& path, const ExperimentTable& table);
core::Result<ExperimentTable> read_experiment_table(const std::string& path);

}  // namespace vil::front
