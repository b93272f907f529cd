#include "experiment.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>
#include <thread>

#include "actuator.h"
#include "cpu_slots.hpp"
#include "cpu_split.hpp"
#include "domain_pick.hpp"
#include "experiment_config.hpp"
#include "experiment_table.hpp"
#include "localization.h"
#include "plan.h"
#include "recording_decoder.hpp"
#include "run_metrics.hpp"
#include "spat.h"
#include "supervisor.hpp"
#include "vehicle.h"
#include "vil/artifacts/twin_summary.hpp"
#include "vil/dds/cdr.hpp"
#include "vil/log/log.hpp"
#include "vil/node/node_runtime.hpp"
#include "vil/recording/recording.hpp"
#include "world.h"

namespace vil::front {

namespace {

// Wide enough for the longest strategy name and a space.
constexpr int kStrategyColumn = 20;

// The lockstep protocol's own topics: about two thirds of a run's samples,
// none of them read by the measurement or the report.
constexpr std::string_view kUnmeasuredTopics = "clock/tick,clock/ack";
constexpr int kDomainsPerExperiment = 80;

// What the runs started and not yet measured hold (their DDS domains, their CPU slots).
std::vector<int> held_by_running(const std::vector<int>& held_by_run, const std::vector<bool>& measured) {
  std::vector<int> running;
  for (std::size_t k = 0; k < held_by_run.size(); ++k) {
    if (held_by_run[k] >= 0 && !measured[k]) running.push_back(held_by_run[k]);
  }
  return running;
}

struct RunPlan {
  std::string strategy;
  int seed = 0;
  double demand_scale = 1.0;
  std::string stem;  // dir/strategy-seedN; at another demand scale, dir/strategy-scaleX-seedN
};

struct RunResult {
  RunPlan plan;
  int exit_code = -1;
  double wall_s = 0.0;
  RunMetrics metrics;
  int ego_collisions = -1;
  bool route_complete = false;
  std::string error;
  std::vector<std::pair<std::string, double>> cpu_s;  // per process of the run, from its `vil run` log
};

double seconds(std::int64_t ns) {
  return static_cast<double>(ns) * 1e-9;
}

const char* phase_name(msg::SignalPhase p) {
  switch (p) {
    case msg::PHASE_RED: return "red";
    case msg::PHASE_YELLOW: return "yellow";
    case msg::PHASE_GREEN: return "green";
    case msg::PHASE_UNAVAILABLE: break;
  }
  return "unavailable";
}

void add_signal_samples(const msg::Spat& m, double t, std::vector<SignalSample>& out) {
  for (const auto& g : m.signals()) {
    out.push_back({t, g.intersection_id() + "/" + std::to_string(g.signal_group()), g.stop_line_s_m(),
                   g.available() ? phase_name(g.phase()) : "unavailable"});
  }
}

// What `vil report` draws, beside the recording: the ego at 10 Hz with its
// energy so far, and every signal's phase intervals.
void write_run_trace(const std::string& stem, const MetricsInputs& in) {
  std::ofstream trace(stem + ".trace.csv");
  trace << "t_s,s_m,speed_mps,lane_index,energy_kwh\n" << std::setprecision(10);
  for (const auto& p : run_trace(in, 0.1)) {
    trace << p.t_s << ',' << p.s_m << ',' << p.speed_mps << ',' << p.lane_index << ',' << p.energy_kwh << '\n';
  }
  std::ofstream phases(stem + ".signals.csv");
  phases << "signal,stop_line_s_m,phase,start_s,end_s\n" << std::setprecision(10);
  for (const auto& i : in.signals) {
    phases << i.signal << ',' << i.stop_line_s_m << ',' << i.phase << ',' << i.start_s << ',' << i.end_s << '\n';
  }
}

// The CPU seconds of each process, from the run's `vil run` log.
void read_cpu_split(RunResult& r) {
  std::ifstream log(r.plan.stem + ".log");
  const std::string text((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
  r.cpu_s.clear();
  for (auto& [name, value] : parse_cpu_split(text)) {
    if (name != "wall_s") r.cpu_s.emplace_back(std::move(name), value);
  }
}

// The figures of one run from its recording and the twin's summary.
void read_run(RunResult& r) {
  auto reader = recording::RecordingReader::open(r.plan.stem + ".db");
  if (!reader) {
    r.error = reader.error().message;
    return;
  }
  MetricsInputs in;
  std::vector<std::pair<double, double>> torque_at;  // t, wheel torque request
  std::vector<SignalSample> signals;
  std::map<std::string, int> vehicle_ids;
  const auto t_of = [](const recording::RecordedSample& s) { return seconds(s.source_stamp_ns); };
  using Sample = recording::RecordedSample;
  bool keeping_lane = false;
  RecordingDecoder decoder;
  decoder
      .on<msg::Localization>(
          dds::topic::kLocalization,
          [&](const msg::Localization& m, const Sample& s) {
            in.ego.push_back({t_of(s), m.s_m(), m.speed_mps(), m.lane_index(), m.e_y_m(), keeping_lane});
          })
      .on<msg::EnergyMeasurement>(dds::topic::kEnergyMeasurement,
                                  [&](const msg::EnergyMeasurement& m, const Sample& s) {
                                    in.energy.push_back({t_of(s), m.fuel_power_w(), m.battery_power_w()});
                                  })
      .on<msg::ActuatorStatus>(dds::topic::kActuatorStatus,
                               [&](const msg::ActuatorStatus& m, const Sample& s) {
                                 in.failsafe.push_back(m.state() == msg::ACTUATOR_FAILSAFE);
                                 torque_at.emplace_back(t_of(s), m.wheel_torque_request_nm());
                               })
      .on<msg::Trajectory>(dds::topic::kTrajectory,
                           [&](const msg::Trajectory& m, const Sample&) {
                             in.plans.push_back({m.planner() == msg::PLANNER_LANE_KEEPING_BACKUP,
                                                 m.planner() == msg::PLANNER_EMERGENCY_STOP});
                             keeping_lane = m.planner() == msg::PLANNER_LANE_KEEPING ||
                                            m.planner() == msg::PLANNER_LANE_KEEPING_BACKUP;
                           })
      .on<msg::LaneDecision>(dds::topic::kLaneDecision,
                             [&](const msg::LaneDecision& m, const Sample&) {
                               if (m.lane_change_outcome() == msg::LC_OUTCOME_NONE) return;
                               in.lane_change_ends.push_back(
                                   {static_cast<std::size_t>(m.lane_change_outcome()) - 1, m.lane_change_committed()});
                             })
      .on<msg::Spat>(dds::topic::kSpat,
                     [&](const msg::Spat& m, const Sample& s) { add_signal_samples(m, t_of(s), signals); })
      .on<msg::WorldVehicles>(dds::topic::kWorldVehicles, [&](const msg::WorldVehicles& m, const Sample& s) {
        for (const auto& v : m.vehicles()) {
          const int id = vehicle_ids.emplace(v.id(), static_cast<int>(vehicle_ids.size())).first->second;
          in.neighbours.push_back({t_of(s), v.s_m(), v.length_m(), v.lane_index(), v.speed_mps(), id});
        }
      });
  const auto status = decoder.read(*reader.value());
  if (status && !decoder.undecodable().empty()) {
    r.error = r.plan.stem + ".db has samples that do not decode (" + decoder.undecodable_summary() +
              "): its figures would leave them out";
    return;
  }
  if (!status) {
    r.error = status.error().message;
    return;
  }
  if (in.ego.empty()) {
    r.error = "no localization in " + r.plan.stem + ".db: the run never drove (see its log)";
    return;
  }
  std::size_t k = 0;
  for (const auto& [t, torque] : torque_at) {  // each torque with the ego's speed at its time
    while (k + 1 < in.ego.size() && in.ego[k + 1].t_s <= t) ++k;
    if (!in.ego.empty()) in.torque.push_back({t, torque, in.ego[k].speed_mps});
  }
  in.signals = signal_intervals(signals);
  r.metrics = compute_run_metrics(in);
  write_run_trace(r.plan.stem, in);
  if (auto summary = artifacts::read_twin_summary(r.plan.stem + ".json")) {
    r.ego_collisions = static_cast<int>(summary.value().ego_collisions);
    r.route_complete = summary.value().route_complete;
  } else if (r.error.empty()) {
    r.error = summary.error().message;
  }
  read_cpu_split(r);
}

// The runs of one strategy at one demand scale that were measured (a failed run has no figures).
std::vector<const RunResult*> measured(const std::vector<RunResult>& runs, const std::string& strategy, double scale) {
  std::vector<const RunResult*> out;
  for (const auto& r : runs) {
    if (r.plan.strategy == strategy && r.plan.demand_scale == scale && r.error.empty()) out.push_back(&r);
  }
  return out;
}

struct Spread {
  double mean = 0.0, sd = 0.0;
  std::size_t runs = 0;
};

template <class F>
Spread spread(const std::vector<const RunResult*>& runs, F value) {
  Spread s;
  s.runs = runs.size();
  if (runs.empty()) return s;
  for (const auto* r : runs) s.mean += value(*r) / static_cast<double>(runs.size());
  for (const auto* r : runs) {
    s.sd += (value(*r) - s.mean) * (value(*r) - s.mean) / static_cast<double>(runs.size() > 1 ? runs.size() - 1 : 1);
  }
  s.sd = std::sqrt(s.sd);
  return s;
}

std::string fixed(double v, int digits) {
  std::ostringstream o;
  o << std::fixed << std::setprecision(digits) << v;
  return o.str();
}

std::string signed_fixed(double v, int digits) {
  return (v >= 0.0 ? "+" : "") + fixed(v, digits);
}

// Where the experiment's CPU went, summed over its runs.
void print_cpu_split(const std::vector<RunResult>& runs) {
  std::vector<std::pair<std::string, double>> total;
  double all = 0.0;
  for (const auto& r : runs) {
    for (const auto& [process, s] : r.cpu_s) {
      auto it = std::find_if(total.begin(), total.end(), [&](const auto& t) { return t.first == process; });
      if (it == total.end()) it = total.insert(total.end(), {process, 0.0});
      it->second += s;
      all += s;
    }
  }
  if (all <= 0.0) return;
  std::cout << "CPU time per process, all runs:";
  for (const auto& [process, s] : total) {
    std::cout << "  " << process << " " << fixed(s, 0) << " s (" << fixed(100.0 * s / all, 0) << " %)";
  }
  std::cout << "\n";
}

void print_run_rows(const std::vector<RunResult>& runs, double scale) {
  std::cout << "\n"
            << std::left << std::setw(kStrategyColumn) << "strategy" << std::right << std::setw(5) << "seed"
            << std::setw(8) << "MPGe" << std::setw(8) << "kWh" << std::setw(10) << "model kWh" << std::setw(7)
            << "stops" << std::setw(8) << "time s" << std::setw(8) << "starts" << std::setw(6) << "LCs" << std::setw(8)
            << "LC fail" << std::setw(8) << "e-stop" << std::setw(10) << "gap ahead" << std::setw(9) << "min gap"
            << std::setw(7) << "coll." << std::setw(7) << "f-safe" << std::setw(9) << "e_y p99" << std::setw(9)
            << "complete"
            << "\n";
  for (const auto& r : runs) {
    if (r.plan.demand_scale != scale) continue;
    const auto& m = r.metrics;
    std::cout << std::left << std::setw(kStrategyColumn) << r.plan.strategy << std::right << std::setw(5)
              << r.plan.seed;
    if (!r.error.empty()) {
      std::cout << "  " << r.error << "\n";
      continue;
    }
    std::cout << std::setw(8) << fixed(m.mpge, 1) << std::setw(8) << fixed(m.energy_kwh, 3) << std::setw(10)
              << fixed(m.model_energy_kwh, 3) << std::setw(7) << m.full_stops << std::setw(8)
              << fixed(m.travel_time_s, 0) << std::setw(8) << m.engine_starts << std::setw(6) << m.lane_changes
              << std::setw(8) << m.lane_change_failures << std::setw(8) << m.emergency_stop_plans << std::setw(10)
              << (m.min_gap_ahead_m < 0 ? std::string("-") : fixed(m.min_gap_ahead_m, 1)) << std::setw(9)
              << (m.min_gap_m < 0 ? std::string("-") : fixed(m.min_gap_m, 1)) << std::setw(7) << r.ego_collisions
              << std::setw(7) << m.failsafe_activations << std::setw(9)
              << (m.lateral_error_p99_m < 0 ? std::string("-") : fixed(m.lateral_error_p99_m, 2)) << std::setw(9)
              << (r.route_complete ? "yes" : "no") << "\n";
  }
}

void print_means(const std::vector<RunResult>& runs, const std::vector<std::string>& strategies, double scale) {
  std::cout << "\nmean ± sd\n";
  const auto mpge = [](const RunResult& r) { return r.metrics.mpge; };
  const auto stops = [](const RunResult& r) { return static_cast<double>(r.metrics.full_stops); };
  const auto time = [](const RunResult& r) { return r.metrics.travel_time_s; };
  const auto kwh = [](const RunResult& r) { return r.metrics.energy_kwh; };
  const auto starts = [](const RunResult& r) { return static_cast<double>(r.metrics.engine_starts); };
  const auto& base = strategies.front();
  const auto base_runs = measured(runs, base, scale);
  for (const auto& s : strategies) {
    const auto mine = measured(runs, s, scale);
    if (mine.empty()) {
      std::cout << std::left << std::setw(kStrategyColumn) << s << std::right << " no run measured\n";
      continue;
    }
    const auto a = spread(mine, mpge), b = spread(mine, stops), c = spread(mine, time), d = spread(mine, kwh),
               e = spread(mine, starts);
    std::cout << std::left << std::setw(kStrategyColumn) << s << std::right << " MPGe " << fixed(a.mean, 1) << " ± "
              << fixed(a.sd, 1) << "   kWh " << fixed(d.mean, 3) << " ± " << fixed(d.sd, 3) << "   stops "
              << fixed(b.mean, 1) << " ± " << fixed(b.sd, 1) << "   time " << fixed(c.mean, 0) << " ± "
              << fixed(c.sd, 0) << " s   engine starts " << fixed(e.mean, 0) << " ± " << fixed(e.sd, 0) << " ("
              << a.runs << " runs)";
    if (s != base && !base_runs.empty()) {
      const auto pct = [](double x, double ref) { return signed_fixed(ref != 0.0 ? 100.0 * (x - ref) / ref : 0.0, 1); };
      std::cout << "   vs " << base << ": MPGe " << pct(a.mean, spread(base_runs, mpge).mean) << " %, stops "
                << pct(b.mean, spread(base_runs, stops).mean) << " %, time "
                << pct(c.mean, spread(base_runs, time).mean) << " %";
    }
    std::cout << "\n";
  }
}

// Counts of each strategy summed over its seeds: a total, and its classes
// (named by `names`), read off each run's figures by `of`.
struct CountTable {
  std::string title;
  const char* total_heading;
  std::vector<std::string> names;
  int width;
  std::function<std::pair<int, std::vector<int>>(const RunMetrics&)> of;
};

void print_counts(const CountTable& t, const std::vector<RunResult>& runs, const std::vector<std::string>& strategies,
                  double scale) {
  std::cout << "\n"
            << t.title << "\n"
            << std::left << std::setw(kStrategyColumn) << "strategy" << std::right << std::setw(10) << t.total_heading;
  for (const auto& name : t.names) std::cout << std::setw(t.width) << name;
  std::cout << "\n";
  for (const auto& s : strategies) {
    int total = 0;
    std::vector<int> classes(t.names.size(), 0);
    for (const auto* r : measured(runs, s, scale)) {
      const auto [n, by_class] = t.of(r->metrics);
      total += n;
      for (std::size_t k = 0; k < classes.size(); ++k) classes[k] += by_class[k];
    }
    std::cout << std::left << std::setw(kStrategyColumn) << s << std::right << std::setw(10) << total;
    for (int n : classes) std::cout << std::setw(t.width) << n;
    std::cout << "\n";
  }
}

const CountTable& stop_cause_table() {
  static const CountTable t = [] {
    CountTable c{"full stops by cause, all seeds (\"other lane passed\": the most a lane choice could avoid)",
                 "stops",
                 {},
                 24,
                 [](const RunMetrics& m) {
                   return std::make_pair(m.full_stops,
                                         std::vector<int>(m.stops_by_cause.begin(), m.stops_by_cause.end()));
                 }};
    for (std::size_t k = 0; k < kStopCauseCount; ++k) c.names.emplace_back(stop_cause_name(static_cast<StopCause>(k)));
    return c;
  }();
  return t;
}

using LaneChangeCounts = std::array<int, kLaneChangeOutcomeCount>;

// Lane-change requests (or the started ones) by outcome: `total` and `by_outcome` of each run.
CountTable lane_change_table(std::string title, const char* total_heading, int RunMetrics::*total,
                             LaneChangeCounts RunMetrics::*by_outcome) {
  return {std::move(title),
          total_heading,
          {std::begin(kLaneChangeOutcomeNames), std::end(kLaneChangeOutcomeNames)},
          19,
          [total, by_outcome](const RunMetrics& m) {
            return std::make_pair(m.*total, std::vector<int>((m.*by_outcome).begin(), (m.*by_outcome).end()));
          }};
}

const CountTable& lane_change_outcome_table() {
  static const CountTable t = lane_change_table("lane-change requests by outcome, all seeds", "requests",
                                                &RunMetrics::lane_change_requests, &RunMetrics::lane_change_outcomes);
  return t;
}

const CountTable& committed_outcome_table() {
  static const CountTable t = lane_change_table("lane changes started, by outcome, all seeds", "started",
                                                &RunMetrics::lane_changes_committed, &RunMetrics::committed_outcomes);
  return t;
}

// The figures compared seed by seed: name, unit, how to read it off a run, digits, and whether higher is better.
struct PairedFigure {
  const char* name;
  const char* unit;
  double (*value)(const RunResult&);
  int digits;
  bool higher_is_better;
};
constexpr PairedFigure kPairedFigures[] = {
    {"mpge", "MPGe", [](const RunResult& r) { return r.metrics.mpge; }, 1, true},
    {"full_stops", "stops", [](const RunResult& r) { return static_cast<double>(r.metrics.full_stops); }, 1, false},
    {"travel_time_s", "s", [](const RunResult& r) { return r.metrics.travel_time_s; }, 0, false},
};

std::vector<SeedFigure> seed_figures(const std::vector<RunResult>& runs, const std::string& strategy, double scale,
                                     const PairedFigure& f) {
  std::vector<SeedFigure> out;
  for (const auto* r : measured(runs, strategy, scale)) out.push_back({r->plan.seed, f.value(*r)});
  return out;
}

PairedChange paired(const std::vector<RunResult>& runs, const std::string& reference, const std::string& strategy,
                    double scale, const PairedFigure& f) {
  // Within half the printed digit is the same figure.
  const double same_within = 0.5 * std::pow(10.0, -f.digits);
  return paired_change(seed_figures(runs, reference, scale, f), seed_figures(runs, strategy, scale, f),
                       f.higher_is_better, same_within);
}

// Each strategy against the first on the same seeds: the spread of the
// per-seed differences is what the traffic leaves of the comparison, which
// the spreads of the means above mix with the seeds' own differences.
void print_paired(const std::vector<RunResult>& runs, const std::vector<std::string>& strategies, double scale) {
  const auto& base = strategies.front();
  if (strategies.size() < 2) return;
  std::cout << "\nagainst " << base
            << " seed by seed (the same traffic): mean ± sd of the difference [95 % bootstrap interval]\n";
  for (std::size_t k = 1; k < strategies.size(); ++k) {
    std::cout << std::left << std::setw(kStrategyColumn) << strategies[k] << std::right;
    for (const auto& f : kPairedFigures) {
      const auto c = paired(runs, base, strategies[k], scale, f);
      if (c.seeds == 0) {
        std::cout << " no seed measured in both";
        break;
      }
      std::cout << "  " << signed_fixed(c.mean, f.digits) << " ± " << fixed(c.sd, f.digits) << " " << f.unit << " ["
                << signed_fixed(c.interval_95_low, f.digits) << ", " << signed_fixed(c.interval_95_high, f.digits)
                << "] (better on " << c.better << " of " << c.seeds << ", worse on " << c.worse << ")";
    }
    std::cout << "\n";
  }
}

void print_results(const std::vector<RunResult>& runs, const ExperimentArgs& args) {
  for (double scale : args.demand_scales) {
    if (args.demand_scales.size() > 1) std::cout << "\n=== demand scale " << demand_scale_text(scale) << " ===\n";
    print_run_rows(runs, scale);
    print_means(runs, args.strategies, scale);
    print_paired(runs, args.strategies, scale);
    print_counts(stop_cause_table(), runs, args.strategies, scale);
    print_counts(lane_change_outcome_table(), runs, args.strategies, scale);
    print_counts(committed_outcome_table(), runs, args.strategies, scale);
  }
}

RunRecord run_record(const RunResult& r) {
  const auto& m = r.metrics;
  RunRecord o;
  o.strategy = r.plan.strategy;
  o.seed = r.plan.seed;
  o.demand_scale = r.plan.demand_scale;
  o.stem = std::filesystem::path(r.plan.stem).filename().string();
  o.exit_code = r.exit_code;
  o.wall_s = r.wall_s;
  o.mpge = m.mpge;
  o.energy_kwh = m.energy_kwh;
  o.model_energy_kwh = m.model_energy_kwh;
  o.engine_starts = m.engine_starts;
  o.full_stops = m.full_stops;
  o.travel_time_s = m.travel_time_s;
  o.distance_m = m.distance_m;
  o.lane_changes = m.lane_changes;
  o.min_gap_m = m.min_gap_m;
  o.min_gap_ahead_m = m.min_gap_ahead_m;
  o.lateral_error_p99_m = m.lateral_error_p99_m;
  o.ego_collisions = r.ego_collisions;
  o.failsafe_activations = m.failsafe_activations;
  o.lane_change_failures = m.lane_change_failures;
  o.emergency_stop_plans = m.emergency_stop_plans;
  for (std::size_t c = 0; c < kStopCauseCount; ++c) {
    o.stops_by_cause[stop_cause_key(static_cast<StopCause>(c))] = m.stops_by_cause[c];
  }
  for (std::size_t i = 0; i < m.stops.size(); ++i) {
    const auto& e = m.stops[i];
    const auto& f = m.stop_findings[i];
    o.stops.push_back({e.t_s, e.s_m, e.lane_index, stop_cause_name(f.cause), f.signal, f.phase, f.own_lane_ahead,
                       f.other_lane_passed, f.green_in_s});
  }
  for (const auto& e : m.lane_change_points) o.lane_change_points.push_back({e.t_s, e.s_m, e.lane_index});
  o.lane_change_requests = m.lane_change_requests;
  o.lane_changes_committed = m.lane_changes_committed;
  for (std::size_t k = 0; k < kLaneChangeOutcomeCount; ++k) {
    o.lane_change_outcomes[kLaneChangeOutcomeKeys[k]] = m.lane_change_outcomes[k];
    o.committed_outcomes[kLaneChangeOutcomeKeys[k]] = m.committed_outcomes[k];
  }
  o.route_complete = r.route_complete;
  o.error = r.error;
  return o;
}

ExperimentTable experiment_table(const std::vector<RunResult>& runs, const ExperimentArgs& args) {
  ExperimentTable t;
  t.strategies = args.strategies;
  t.demand_scales = args.demand_scales;
  for (const auto& r : runs) t.runs.push_back(run_record(r));
  for (double scale : args.demand_scales) {
    for (std::size_t k = 1; k < args.strategies.size(); ++k) {
      for (const auto& f : kPairedFigures) {
        const auto c = paired(runs, args.strategies.front(), args.strategies[k], scale, f);
        t.paired.push_back({args.strategies[k], args.strategies.front(), f.name, scale, c.seeds, c.mean, c.sd,
                            c.interval_95_low, c.interval_95_high, c.better, c.worse});
      }
    }
  }
  return t;
}

std::string default_dir() {
  const std::time_t now = std::time(nullptr);
  std::tm parts{};
  localtime_r(&now, &parts);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", &parts);
  return executable_dir() + "/../runs/experiment-" + stamp;
}

std::string quoted(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string command_line(const ExperimentArgs& a) {
  std::string c = "vil experiment --runs " + std::to_string(a.runs) + " --first-seed " + std::to_string(a.first_seed) +
                  " --strategies ";
  for (std::size_t i = 0; i < a.strategies.size(); ++i) c += (i ? "," : "") + a.strategies[i];
  if (!a.scenario.empty()) c += " --scenario " + a.scenario;
  if (a.demand_scales != std::vector<double>{1.0}) {
    c += " --demand-scale ";
    for (std::size_t i = 0; i < a.demand_scales.size(); ++i)
      c += (i ? "," : "") + demand_scale_text(a.demand_scales[i]);
  }
  return c;
}

}  // namespace

int cmd_report(const std::string& dir, const std::string& out, const std::string& command) {
  std::string c = "/usr/bin/python3 " + quoted(std::string(VIL_DEPLOY_DIR) + "/tools/experiment_report.py") + " " +
                  quoted(dir) + " --command " + quoted(command);
  if (!out.empty()) c += " --out " + quoted(out);
  const int status = std::system(c.c_str());
  return status == 0 ? 0 : 1;
}

namespace {

bool write_report(const ExperimentArgs& args, const std::string& dir) {
  if (args.no_report) return true;
  return cmd_report(dir, args.report.empty() ? dir + "/report" : args.report, command_line(args)) == 0;
}

}  // namespace

namespace {

// The planner YAML of the runs goes into their folder: the weights behind the table.
bool keep_planner_config(const ExperimentArgs& args, const std::string& dir) {
  const std::string used =
      args.planner_config.empty() ? std::string(VIL_DEPLOY_DIR) + "/config/planner.yaml" : args.planner_config;
  std::error_code copied;
  std::filesystem::copy_file(used, dir + "/planner.yaml", std::filesystem::copy_options::overwrite_existing, copied);
  if (copied) spdlog::error("experiment: cannot copy the planner configuration '{}': {}", used, copied.message());
  return !copied;
}

}  // namespace

namespace {

// A run's `vil run` arguments, its DDS domain left to whoever starts it.
std::vector<std::string> run_args(const ExperimentArgs& args, const RunPlan& p) {
  std::vector<std::string> a{"run",
                             "--mode",
                             "lockstep",
                             "--strategy",
                             p.strategy,
                             "--seed",
                             std::to_string(p.seed),
                             "--record",
                             p.stem + ".db",
                             "--record-exclude",
                             std::string(kUnmeasuredTopics),
                             "--summary",
                             p.stem + ".json",
                             "--duration-s",
                             std::to_string(args.duration_s)};
  if (!args.scenario.empty()) a.insert(a.end(), {"--scenario", args.scenario});
  if (!args.planner_config.empty()) a.insert(a.end(), {"--planner-config", args.planner_config});
  if (p.demand_scale != 1.0) a.insert(a.end(), {"--demand-scale", demand_scale_text(p.demand_scale)});
  return a;
}

// The first run's processes check their configuration once, before any run
// starts: a bad scenario or planner file stops the experiment here, with the
// refusing process's reason, instead of failing every run.
bool configuration_valid(const ExperimentArgs& args, const RunPlan& first) {
  Supervisor sup(executable_dir());
  std::vector<std::string> a = run_args(args, first);
  a.insert(a.end(), {"--domain", std::to_string(args.first_domain), "--check-config"});
  if (!sup.start({"vil", a, "", "", {}, {}})) return false;
  sup.wait_all();
  return sup.children().front().exit_code == 0;
}

}  // namespace

namespace {

std::vector<RunPlan> plan_runs(const ExperimentArgs& args, const std::string& dir) {
  std::vector<RunPlan> plans;
  for (double scale : args.demand_scales) {
    const std::string tag = scale == 1.0 ? "" : "-scale" + demand_scale_text(scale);
    for (const auto& s : args.strategies) {
      for (int k = 0; k < args.runs; ++k) {
        const int seed = args.first_seed + k;
        plans.push_back({s, seed, scale, dir + "/" + s + tag + "-seed" + std::to_string(seed)});
      }
    }
  }
  return plans;
}

// The table, the JSON and the report of measured runs; 0 when every run was measured.
int publish_results(const ExperimentArgs& args, const std::string& dir, const std::vector<RunResult>& results) {
  const auto table = experiment_table(results, args);
  bool written = true;
  for (const auto& path : {args.json, dir + "/experiment.json"}) {
    if (path.empty()) continue;
    if (auto ok = write_experiment_table(path, table); !ok) {
      spdlog::error("experiment: {}", ok.error().message);
      written = false;
    }
  }
  const bool ok = std::all_of(results.begin(), results.end(), [](const RunResult& r) { return r.error.empty(); });
  return ok && written && write_report(args, dir) ? 0 : 1;
}

int measure_recorded_runs(const ExperimentArgs& args, const std::string& dir, const std::vector<RunPlan>& plans) {
  std::vector<RunResult> results(plans.size());
  for (std::size_t i = 0; i < plans.size(); ++i) {
    results[i].plan = plans[i];
    results[i].exit_code = 0;
    read_run(results[i]);
  }
  print_results(results, args);
  return publish_results(args, dir, results);
}

void print_run_ended(std::size_t done, std::size_t total, const RunResult& r) {
  std::cout << "[" << done << "/" << total << "] " << r.plan.strategy << " seed " << r.plan.seed << ": "
            << (r.error.empty()
                    ? fixed(r.metrics.travel_time_s, 0) + " s simulated, " + std::to_string(r.metrics.full_stops) +
                          " stops, " + fixed(r.metrics.mpge, 1) + " MPGe"
                    : r.error)
            << " (" << fixed(r.wall_s, 0) << " s wall)" << std::endl;
}

// The runs of an experiment, `jobs` at a time: each on a free DDS domain and
// a CPU slot of its own, measured from its recording as soon as it ends.
class RunBatch {
 public:
  RunBatch(const ExperimentArgs& args, std::vector<RunPlan> plans, int domain_count)
      : args_(args),
        plans_(std::move(plans)),
        domain_count_(domain_count),
        sup_(executable_dir()),
        results_(plans_.size()),
        started_(plans_.size()),
        measured_(plans_.size(), false),
        domain_of_run_(plans_.size(), -1),
        slot_of_run_(plans_.size(), -1),
        cpus_(args.cpu_per_run ? allowed_cpus().value_or(std::vector<int>{}) : std::vector<int>{}) {}

  bool finished() const { return done_ == plans_.size(); }
  const std::vector<RunResult>& results() const { return results_; }
  void stop() { sup_.stop_all(5.0); }

  // Starts the runs a free slot is waiting for; false on an error that ends the experiment.
  bool start_due() {
    for (std::size_t next = sup_.children().size(); next < plans_.size() && next - done_ < std::size_t(args_.jobs);
         ++next) {
      if (!start(next)) return false;
    }
    return true;
  }

  // Measures the runs that ended since the last call.
  void collect_ended() {
    sup_.poll();
    bool run_ended = false;
    for (std::size_t k = 0; k < sup_.children().size(); ++k) {
      const auto& child = sup_.children()[k];
      if (!child.exited || measured_[k]) continue;
      measured_[k] = true;
      run_ended = true;
      auto& r = results_[k];
      r.exit_code = child.exit_code;
      r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started_[k]).count();
      read_run(r);
      if (r.exit_code != 0) r.error = "vil run: " + child.how + " (see " + r.plan.stem + ".log)";
      print_run_ended(++done_, plans_.size(), r);
    }
    if (run_ended) widen_the_last_runs();
  }

 private:
  bool start(std::size_t next) {
    const auto& p = plans_[next];
    const auto domain = pick_free_domain(args_.first_domain, domain_count_, static_cast<int>(next),
                                         held_by_running(domain_of_run_, measured_), domain_in_use_on_host);
    if (!domain) {
      spdlog::error("experiment: every DDS domain of {}-{} is in use on this host (another run or test?)",
                    args_.first_domain, args_.first_domain + domain_count_ - 1);
      return false;
    }
    domain_of_run_[next] = *domain;
    slot_of_run_[next] = free_slot(held_by_running(slot_of_run_, measured_), args_.jobs).value_or(0);
    std::vector<std::string> a = run_args(args_, p);
    a.insert(a.end(), {"--domain", std::to_string(*domain)});
    const ChildSpec spec{"vil", a, p.stem + ".log", "", {}, cpus_of_slot(cpus_, args_.jobs, slot_of_run_[next])};
    std::remove((p.stem + ".db").c_str());
    if (!sup_.start(spec)) {
      spdlog::error("experiment: cannot start run {}", p.stem);
      return false;
    }
    results_[next].plan = p;
    started_[next] = std::chrono::steady_clock::now();
    return true;
  }

  // Once no run waits for a slot, the runs still going get the free CPUs too.
  void widen_the_last_runs() {
    if (cpus_.empty() || sup_.children().size() != plans_.size() || plans_.size() - done_ >= std::size_t(args_.jobs)) {
      return;
    }
    for (std::size_t k = 0; k < plans_.size(); ++k) {
      if (measured_[k] || sup_.children()[k].exited) continue;
      (void)move_tree_affinity(sup_.children()[k].pid, cpus_of_slot(cpus_, args_.jobs, slot_of_run_[k]), cpus_);
    }
  }

  const ExperimentArgs& args_;
  const std::vector<RunPlan> plans_;
  const int domain_count_;
  Supervisor sup_;  // child k is run k: they start in plan order
  std::vector<RunResult> results_;
  std::vector<std::chrono::steady_clock::time_point> started_;
  std::vector<bool> measured_;
  std::vector<int> domain_of_run_;
  std::vector<int> slot_of_run_;
  const std::vector<int> cpus_;
  std::size_t done_ = 0;
};

void print_wall_time(const std::vector<RunResult>& results, std::chrono::steady_clock::time_point t0) {
  double simulated = 0.0;
  for (const auto& r : results) simulated += r.metrics.travel_time_s;
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::cout << "\nwall time " << fixed(wall, 0) << " s for " << fixed(simulated, 0)
            << " s simulated: " << fixed(simulated / std::max(wall, 1e-9), 1) << "x real time\n";
}

SlurmArray slurm_array(const ExperimentArgs& args, const std::vector<RunPlan>& plans, int domain_count) {
  SlurmArray a;
  a.vil = executable_dir() + "/vil";
  a.first_domain = args.first_domain;
  a.domain_count = domain_count;
  a.strategies = args.strategies;
  a.demand_scales = args.demand_scales;
  a.runs = args.runs;
  a.first_seed = args.first_seed;
  for (const auto& p : plans) a.tasks.push_back({p.strategy, p.seed, p.demand_scale, p.stem, run_args(args, p)});
  return a;
}

// The array's runs from the experiment folder: each measured from its
// recording as a local run is, failed where its task failed or left no outcome.
std::vector<RunResult> slurm_results(const std::string& dir, const SlurmArray& a) {
  std::vector<RunResult> results(a.tasks.size());
  for (std::size_t i = 0; i < a.tasks.size(); ++i) {
    const auto& t = a.tasks[i];
    auto& r = results[i];
    r.plan = {t.strategy, t.seed, t.demand_scale, t.stem};
    const auto outcome = read_task_outcome(t.stem);
    if (!outcome) {
      r.error = "no outcome: task " + std::to_string(i) + " did not finish (see " + dir + "/slurm/task-" +
                std::to_string(i) + ".out)";
      continue;
    }
    r.exit_code = outcome.value().exit_code;
    r.wall_s = outcome.value().wall_s;
    read_run(r);
    if (r.exit_code != 0) r.error = "vil run: " + outcome.value().how + " (see " + t.stem + ".log)";
  }
  return results;
}

std::vector<std::size_t> unfinished_tasks(const SlurmArray& a) {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < a.tasks.size(); ++i) {
    const auto o = read_task_outcome(a.tasks[i].stem);
    if (!o || o.value().exit_code != 0) out.push_back(i);
  }
  return out;
}

// The table of the array in `dir`; lists the runs to resubmit, if any, and
// with `t0` the experiment's wall time.
int publish_slurm_results(ExperimentArgs args, const std::string& dir, const SlurmArray& a,
                          const std::chrono::steady_clock::time_point* t0 = nullptr) {
  args.strategies = a.strategies;
  args.demand_scales = a.demand_scales;
  args.runs = a.runs;
  args.first_seed = a.first_seed;
  const auto results = slurm_results(dir, a);
  print_results(results, args);
  std::size_t failed = 0;
  for (std::size_t i = 0; i < results.size(); ++i) {
    if (results[i].error.empty()) continue;
    ++failed;
    std::cout << "task " << i << " (" << results[i].plan.strategy << " seed " << results[i].plan.seed
              << "): " << results[i].error << "\n";
  }
  if (failed > 0) {
    std::cout << failed << " of " << results.size() << " runs failed or left no figures; resubmit them with "
              << "vil experiment --resume " << dir << "\n";
  }
  if (t0 != nullptr) print_wall_time(results, *t0);
  return publish_results(args, dir, results);
}

int run_on_slurm(const ExperimentArgs& args, const std::string& dir, const std::vector<RunPlan>& plans,
                 int domain_count) {
  SlurmArray a = slurm_array(args, plans, domain_count);
  if (auto ok = write_slurm_array(dir, a); !ok) {
    spdlog::error("experiment: {}", ok.error().message);
    return 2;
  }
  std::vector<std::size_t> all(a.tasks.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  const auto t0 = std::chrono::steady_clock::now();
  if (auto ok = submit_and_wait(args.slurm, dir, a, all); !ok) {
    spdlog::error("experiment: {}", ok.error().message);
    return 2;
  }
  return publish_slurm_results(args, dir, a, &t0);
}

// --collect DIR and --resume DIR.
int collect_slurm(const ExperimentArgs& args) {
  const bool resume = !args.resume_dir.empty();
  const std::string dir = resume ? args.resume_dir : args.collect_dir;
  auto array = read_slurm_array(dir);
  if (!array) {
    spdlog::error("experiment: {} (was the experiment run with --executor slurm --record {}?)", array.error().message,
                  dir);
    return 2;
  }
  auto& a = array.value();
  const auto unfinished = unfinished_tasks(a);
  if (resume && !unfinished.empty()) {
    std::cout << "experiment: resubmitting " << unfinished.size() << " of " << a.tasks.size() << " runs\n";
    if (auto ok = submit_and_wait(args.slurm, dir, a, unfinished); !ok) {
      spdlog::error("experiment: {}", ok.error().message);
      return 2;
    }
  }
  return publish_slurm_results(args, dir, a);
}

}  // namespace

int cmd_experiment(const ExperimentArgs& args) {
  if (!args.collect_dir.empty() || !args.resume_dir.empty()) return collect_slurm(args);
  std::string dir = args.dir.empty() ? default_dir() : args.dir;
  // Every task of a Slurm array finds the folder by this path, on its own node.
  if (args.executor == "slurm") dir = std::filesystem::absolute(dir).lexically_normal().string();
  std::error_code made;
  std::filesystem::create_directories(dir, made);
  if (made) {
    spdlog::error("experiment: cannot create the run folder '{}': {}", dir, made.message());
    return 2;
  }
  const std::vector<RunPlan> plans = plan_runs(args, dir);
  if (plans.empty()) {
    spdlog::error("experiment: no run to do (runs {}, {} strategies)", args.runs, args.strategies.size());
    return 2;
  }
  const int domain_count = std::min(kDomainsPerExperiment, kLastDdsDomain + 1 - args.first_domain);
  if (domain_count < args.jobs) {
    spdlog::error("experiment: --first-domain {}: {} runs at a time need domains up to {}, beyond DDS's {}",
                  args.first_domain, args.jobs, args.first_domain + args.jobs - 1, kLastDdsDomain);
    return 2;
  }
  if (args.measure_only) return measure_recorded_runs(args, dir, plans);
  if (!configuration_valid(args, plans.front())) {
    spdlog::error("experiment: the runs' configuration was refused (above); no run started");
    return 2;
  }
  if (!keep_planner_config(args, dir)) return 2;
  if (args.executor == "slurm") return run_on_slurm(args, dir, plans, domain_count);
  std::cout << "experiment: " << plans.size() << " runs (" << args.runs << " seeds × " << args.strategies.size()
            << " strategies"
            << (args.demand_scales.size() > 1 ? " × " + std::to_string(args.demand_scales.size()) + " demand scales"
                                              : "")
            << "), " << args.jobs << " at a time, into " << dir << std::endl;
  const auto t0 = std::chrono::steady_clock::now();
  RunBatch batch(args, plans, domain_count);
  while (!batch.finished() && !node::stop_requested()) {
    if (!batch.start_due()) return 2;
    batch.collect_ended();
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  if (node::stop_requested()) {
    batch.stop();
    return 130;
  }
  print_results(batch.results(), args);
  print_cpu_split(batch.results());
  print_wall_time(batch.results(), t0);
  return publish_results(args, dir, batch.results());
}

}  // namespace vil::front
