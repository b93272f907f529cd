#include "experiment_table.hpp"

#include <nlohmann/json.hpp>

#include "vil/artifacts/json_file.hpp"

namespace vil::front {

NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(EventRecord, t_s, s_m, lane_index)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(StopRecord, t_s, s_m, lane_index, cause, signal, phase, own_lane_ahead,
                                   other_lane_passed, green_in_s)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(RunRecord, strategy, seed, demand_scale, stem, exit_code, wall_s, mpge, energy_kwh,
                                   model_energy_kwh, engine_starts, full_stops, travel_time_s, distance_m, lane_changes,
                                   min_gap_m, min_gap_ahead_m, lateral_error_p99_m, ego_collisions,
                                   failsafe_activations, lane_change_failures, emergency_stop_plans, stops_by_cause,
                                   lane_change_requests, lane_change_outcomes, lane_changes_committed,
                                   committed_outcomes, stops, lane_change_points, route_complete, error)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(PairedRecord, strategy, reference, figure, demand_scale, seeds, mean, sd,
                                   interval_95_low, interval_95_high, better, worse)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(ExperimentTable, strategies, demand_scales, runs, paired)

core::Status write_experiment_table(const std::string& path, const ExperimentTable& table) {
  return artifacts::write_json_file(path, nlohmann::json(table));
}

core::Result<ExperimentTable> read_experiment_table(const std::string& path) {
  return artifacts::read_json_file<ExperimentTable>(path, "experiment table");
}

}  // namespace vil::front
