#pragma once

// The figures of one run of the paper's experiment (issue 7), from the
// samples of its recording: a pure core, no SQLite, no DDS.

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "run_samples.hpp"
#include "stop_causes.hpp"

namespace vil::front {

// One US gallon of gasoline equivalent (the EPA's MPGe).
constexpr double kGallonEquivalentKwh = 33.7;
constexpr double kMetersPerMile = 1609.344;

struct EnergySample {
  double t_s = 0.0;
  double fuel_power_w = 0.0, battery_power_w = 0.0;  // battery: discharge positive
};

struct TorqueSample {  // for the paper's two-parameter energy model
  double t_s = 0.0, wheel_torque_nm = 0.0, speed_mps = 0.0;
};

// How a lane-change request of the planner ended (plan/lane_decision's
// lane_change_outcome), in the order of the message's enum after NONE.
constexpr std::size_t kLaneChangeOutcomeCount = 5;
constexpr const char* kLaneChangeOutcomeKeys[kLaneChangeOutcomeCount] = {"completed", "gap_not_reachable", "called_off",
                                                                         "solver_failure", "safety_rule"};
constexpr const char* kLaneChangeOutcomeNames[kLaneChangeOutcomeCount] = {
    "completed", "gap not reachable", "called off", "solver failure", "safety rule"};

struct LaneChangeEnd {      // one ended lane-change request
  std::size_t outcome = 0;  // index of kLaneChangeOutcomeKeys
  bool committed = false;   // a lane change of it had started
};

struct PlanSample {                 // one published trajectory: which planner made it
  bool lane_change_backup = false;  // the lane-change planner failed; lane keeping took over
  bool emergency_stop = false;      // no planner found a plan; a stop was planned
};

// Where something happened on the route: a full stop (where the ego came to
// rest), a lane change (where it left the old lane).
struct RouteEvent {
  double t_s = 0.0, s_m = 0.0;
  int lane_index = 0;  // the lane it happened in; for a lane change, the new one
};

struct RunMetrics {
  double distance_m = 0.0;
  double travel_time_s = 0.0;
  int full_stops = 0;
  int lane_changes = 0;
  double energy_kwh = 0.0;        // fuel + battery, measured on CAN
  double model_energy_kwh = 0.0;  // the same trajectory under max(c1 T v + c2 v, 0)
  double mpge = 0.0;
  double min_gap_m = -1.0;        // bumper to bumper, same lane, ahead or behind; -1: nobody in the ego's lane
  double min_gap_ahead_m = -1.0;  // ... to the vehicle ahead only: the gap the planner keeps
  // The 99th percentile of |e_y| from the lane centre while a lane-keeping
  // plan was in force (the tracking on curves); -1: no such sample.
  double lateral_error_p99_m = -1.0;
  int failsafe_activations = 0;
  int lane_change_failures = 0;  // plans made by the lane-keeping backup
  int emergency_stop_plans = 0;
  // Fuel flow on CAN rising from zero: the engine started (each start costs
  // fuel of its own; an electric launch or glide burns none).
  int engine_starts = 0;
  std::vector<RouteEvent> stops, lane_change_points;
  std::vector<StopFinding> stop_findings;                           // what each of `stops` stopped for
  int lane_change_requests = 0;                                     // requests of the lane selector that ended
  std::array<int, kLaneChangeOutcomeCount> lane_change_outcomes{};  // ... by kLaneChangeOutcomeKeys
  int lane_changes_committed = 0;                                   // ... those with a lane change started
  std::array<int, kLaneChangeOutcomeCount> committed_outcomes{};    // ... by kLaneChangeOutcomeKeys
  std::array<int, kStopCauseCount> stops_by_cause{};
};

struct MetricsInputs {
  std::vector<EgoSample> ego;        // in time order
  std::vector<EnergySample> energy;  // in time order
  std::vector<TorqueSample> torque;  // in time order
  std::vector<NeighbourSample> neighbours;
  std::vector<SignalInterval> signals;  // every signal's phase intervals (signal_intervals)
  std::vector<bool> failsafe;           // actuator state samples: true while FAILSAFE
  std::vector<PlanSample> plans;
  std::vector<LaneChangeEnd> lane_change_ends;
  double ego_length_m = 4.6;
  double c1 = 4.47, c2 = 1522.23;
};

RunMetrics compute_run_metrics(const MetricsInputs& in);

// The run for the report's figures: the ego every `period_s`, with the
// energy measured on CAN up to then.
struct TracePoint {
  double t_s = 0.0, s_m = 0.0, speed_mps = 0.0, energy_kwh = 0.0;
  int lane_index = 0;
};
std::vector<TracePoint> run_trace(const MetricsInputs& in, double period_s);

// One signal group's phase at one SPaT sample, and the intervals they make.
struct SignalSample {
  double t_s = 0.0;
  std::string signal;  // "intersection/group"
  double stop_line_s_m = 0.0;
  std::string phase;  // red, yellow, green, unavailable
};
// Consecutive samples of a signal in the same phase make one interval, from
// its first sample to the next sample of that signal. In time order per signal.
std::vector<SignalInterval> signal_intervals(const std::vector<SignalSample>& samples);

// Integral of max(c1 T v + c2 v, 0) over the samples (rectangle rule), in J.
double model_energy_j(const std::vector<TorqueSample>& torque, double c1, double c2);

// One figure of one run, by its traffic seed.
struct SeedFigure {
  int seed = 0;
  double value = 0.0;
};
// A strategy against the reference on the seeds both ran (the same
// traffic): the mean and sample spread of the per-seed differences
// (strategy minus reference), and on how many seeds the strategy came out
// better or worse, higher_is_better saying which way is better; a
// difference within same_within counts as neither.
struct PairedChange {
  std::size_t seeds = 0;
  double mean = 0.0, sd = 0.0;
  double interval_95_low = 0.0, interval_95_high = 0.0;  // bootstrap_interval_95 of the mean
  std::size_t better = 0, worse = 0;                     // the other seeds: the same figure
};
// The 95 % percentile bootstrap interval of the mean of `values`: the means
// of `resamples` resamples with replacement, drawn from a fixed seed so that
// the same figures always give the same interval. {0, 0} for no values.
std::pair<double, double> bootstrap_interval_95(const std::vector<double>& values, int resamples = 2000);

PairedChange paired_change(const std::vector<SeedFigure>& reference, const std::vector<SeedFigure>& strategy,
                           bool higher_is_better, double same_within = 0.0);

}  // namespace vil::front
