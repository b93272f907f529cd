#pragma once

// The settings of `vil experiment` from its YAML (deploy/config/experiment.yaml).

#include <set>
#include <string>
#include <vector>

#include "experiment.hpp"
#include "vil/config/config_reader.hpp"
#include "vil/core/result.hpp"
#include "vil/planner/strategy.hpp"
#include "vil/twin/scenario.hpp"

namespace vil::front {

// The strategies `vil experiment` can run (`vil-planner --strategy`).
inline const std::set<std::string> kExperimentStrategies = planner::strategy_name_set();

// A demand scale as flags, run folders, tables and messages write it: 0.6, 1.
std::string demand_scale_text(double scale);

// A list of demand scales to run: not empty, none twice.
core::Status demand_scales_valid(const std::vector<double>& scales);

// Reads the `experiment` section into `args` (each key of the file; the
// folders, the JSON path and the report stay as they are). Every bad key is
// reported at once, by its path and value.
core::Status read_experiment_config(config::ConfigReader& file, ExperimentArgs& args);

}  // namespace vil::front
