// Solve-time benchmarks of the planner cores. Each repetition is a single
// solve, so the p50/p99 statistics over repetitions are per-solve figures.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <optional>
#include <random>
#include <utility>
#include <vector>

#include "../unit/planner_test_params.hpp"
#include "vil/planner/lane_change.hpp"
#include "vil/planner/lane_keeping.hpp"
#include "vil/planner/lane_planner.hpp"
#include "vil/planner/tracking_mpc.hpp"

using namespace vil::planner;

namespace {

// Solves that failed: their repetitions carry no time, so the figures above
// leave them out; the benchmark then exits non-zero and says how many.
int failed_solves = 0;

void solve_failed(benchmark::State& state, const char* what) {
  ++failed_solves;
  state.SkipWithError(what);
}

double percentile(const std::vector<double>& v, double q) {
  std::vector<double> s = v;
  std::sort(s.begin(), s.end());
  return s[static_cast<std::size_t>(q * static_cast<double>(s.size() - 1) + 0.5)];
}
double p50(const std::vector<double>& v) {
  return percentile(v, 0.50);
}
double p99(const std::vector<double>& v) {
  return percentile(v, 0.99);
}

constexpr double kLegalSpeedMps = 13.9;
const FlowSpeedParams kFlow{};
constexpr int kPlanPeriodSteps = 10;  // 1 Hz planner, 0.1 s steps

LaneKeepingProblem lk_problem(double s0, double v0, double front_s) {
  LaneKeepingProblem p = test::lane_keeping_problem();
  p.s0_m = s0;
  p.v0_mps = v0;
  p.front = FrontVehiclePrediction{front_s, 8.0};
  p.v_ref_mps = flow_speed_reference(kLegalSpeedMps, p.front, s0, v0, kFlow);
  return p;
}

void BM_LaneKeepingCold(benchmark::State& state) {
  LaneKeepingPlanner planner;
  for (auto _ : state) {
    auto sol = planner.solve_cold(lk_problem(0.0, 12.0, 60.0));
    benchmark::DoNotOptimize(sol);
    state.counters["ipopt_iterations"] = sol.nlp.iterations;
    if (!sol.ok()) solve_failed(state, "LK cold solve failed");
  }
}

void BM_LaneKeepingWarm(benchmark::State& state) {
  LaneKeepingPlanner warmed;
  const auto first = warmed.solve_cold(lk_problem(0.0, 12.0, 60.0));
  const auto next = lk_problem(first.s_m[kPlanPeriodSteps], first.v_mps[kPlanPeriodSteps], 60.0 + 8.0);
  for (auto _ : state) {
    state.PauseTiming();
    LaneKeepingPlanner planner = warmed;
    state.ResumeTiming();
    auto sol = planner.solve(next, kPlanPeriodSteps);
    benchmark::DoNotOptimize(sol);
    state.counters["ipopt_iterations"] = sol.nlp.iterations;
    if (!sol.ok()) solve_failed(state, "LK warm solve failed");
  }
}

// Closed-loop-like sequences: from each start, one cold solve and then 5 warm
// solves one plan period (10 steps) apart, the front vehicle moved on at its
// speed. Each repetition is one warm solve of the sequence, in turn, so p99
// covers their spread in iterations.
struct WarmStep {
  LaneKeepingPlanner planner;  // as it stood before this solve
  LaneKeepingProblem problem = test::lane_keeping_problem();
};

struct Start {
  double v0_mps;
  std::optional<FrontVehiclePrediction> front;
};

std::vector<WarmStep> warm_sequence(const std::vector<Start>& starts) {
  std::vector<WarmStep> steps;
  for (const auto& start : starts) {
    LaneKeepingPlanner planner;
    LaneKeepingProblem p = test::lane_keeping_problem();
    p.v0_mps = start.v0_mps;
    p.front = start.front;
    p.v_ref_mps = flow_speed_reference(kLegalSpeedMps, p.front, 0.0, p.v0_mps, kFlow);
    auto sol = planner.solve_cold(p);
    if (!sol.ok()) ++failed_solves;
    for (int k = 0; k < 5 && sol.ok(); ++k) {
      p.s0_m = sol.s_m[kPlanPeriodSteps];
      p.v0_mps = sol.v_mps[kPlanPeriodSteps];
      p.torque0_nm = sol.torque_nm[kPlanPeriodSteps];
      if (p.front) p.front->s_m += p.front->speed_mps * kHorizonDt_s * kPlanPeriodSteps;
      p.v_ref_mps = flow_speed_reference(kLegalSpeedMps, p.front, p.s0_m, p.v0_mps, kFlow);
      steps.push_back({planner, p});
      sol = planner.solve(p, kPlanPeriodSteps);
      if (!sol.ok()) ++failed_solves;
    }
  }
  return steps;
}

// Free road, slower, stopped and standing vehicles (a queue, a red stop line), slow and fast starts.
std::vector<Start> scenario_starts() {
  return {{12.0, std::nullopt},
          {6.0, std::nullopt},
          {12.0, FrontVehiclePrediction{40.0, 8.0}},
          {13.0, FrontVehiclePrediction{70.0, 5.0}},
          {10.0, FrontVehiclePrediction{60.0, 0.0}},
          {13.9, FrontVehiclePrediction{120.0, 0.0}},
          {4.0, FrontVehiclePrediction{25.0, 2.0}},
          {11.0, FrontVehiclePrediction{35.0, 11.0}}};
}

// 16 starts drawn with a fixed seed: a quarter on a free road, a quarter
// behind a standing vehicle, half behind a moving one.
std::vector<Start> random_starts() {
  std::mt19937 rng(20261217);
  std::uniform_real_distribution<double> speed(0.0, kLegalSpeedMps), gap(15.0, 150.0), front_speed(0.0, 12.0),
      pick(0.0, 1.0);
  std::vector<Start> starts;
  for (int i = 0; i < 16; ++i) {
    const double v0 = speed(rng);
    const double kind = pick(rng);
    if (kind < 0.25) {
      starts.push_back({v0, std::nullopt});
    } else {
      const double g = gap(rng);
      starts.push_back({v0, FrontVehiclePrediction{g, kind < 0.5 ? 0.0 : front_speed(rng)}});
    }
  }
  return starts;
}

void solve_warm_steps_in_turn(benchmark::State& state, const std::vector<WarmStep>& steps, std::size_t& next) {
  for (auto _ : state) {
    state.PauseTiming();
    const WarmStep& step = steps[next++ % steps.size()];
    LaneKeepingPlanner planner = step.planner;
    state.ResumeTiming();
    auto sol = planner.solve(step.problem, kPlanPeriodSteps);
    benchmark::DoNotOptimize(sol);
    state.counters["ipopt_iterations"] = sol.nlp.iterations;
    if (!sol.ok()) solve_failed(state, "LK warm solve failed");
  }
  state.counters["warm_solves_in_sequence"] = static_cast<double>(steps.size());
}

// Each sequence is built once; each repetition (a new call) takes its next solve.
void BM_LaneKeepingWarmSequence(benchmark::State& state) {
  static const std::vector<WarmStep> steps = warm_sequence(scenario_starts());
  static std::size_t next = 0;
  solve_warm_steps_in_turn(state, steps, next);
}

void BM_LaneKeepingWarmRandomStarts(benchmark::State& state) {
  static const std::vector<WarmStep> steps = warm_sequence(random_starts());
  static std::size_t next = 0;
  solve_warm_steps_in_turn(state, steps, next);
}

LaneChangeProblem lc_problem(std::vector<SurroundingVehicleState> vehicles) {
  LaneChangeProblem p;
  p.v0_mps = 11.0;
  p.y_target_m = 3.5;
  p.e_y_min_m = -1.75;
  p.e_y_max_m = 5.25;
  p.vehicles = std::move(vehicles);
  return p;
}

void solve_each_repetition(benchmark::State& state, LaneChangeProblem& p) {
  const auto fs = select_free_space(p, 1.75, 4.6);
  if (fs) p.free_space = *fs;
  for (auto _ : state) {
    auto sol = solve_lane_change(p, NlpSettings{});
    benchmark::DoNotOptimize(sol);
    state.counters["ipopt_iterations"] = sol.nlp.iterations;
    state.counters["obca_pairs"] = sol.obca_pairs;
    if (!sol.ok()) solve_failed(state, "LC solve failed");
  }
}

void BM_LaneChange(benchmark::State& state) {
  const std::vector<SurroundingVehicleState> pool = {{20.0, 0.0, 8.0, 4.6, 1.8},   {-40.0, 3.5, 11.0, 4.6, 1.8},
                                                     {60.0, 0.0, 9.0, 4.6, 1.8},   {70.0, 3.5, 12.0, 4.6, 1.8},
                                                     {-30.0, 0.0, 10.0, 4.6, 1.8}, {130.0, 3.5, 12.0, 4.6, 1.8}};
  auto p = lc_problem({pool.begin(), pool.begin() + state.range(0)});
  solve_each_repetition(state, p);
}

// Six vehicles within 30 m of the ego, three in each lane, so that most of
// their (vehicle, step) pairs are within the ego's reach and keep their OBCA
// constraints (in BM_LaneChange/6 three of the six are never reachable in
// the 5 s horizon and add none).
void BM_LaneChangeDense(benchmark::State& state) {
  auto p = lc_problem({{14.0, 0.0, 9.0, 4.6, 1.8},
                       {28.0, 0.0, 9.0, 4.6, 1.8},
                       {-13.0, 0.0, 11.0, 4.6, 1.8},
                       {-16.0, 3.5, 11.0, 4.6, 1.8},
                       {30.0, 3.5, 12.0, 4.6, 1.8},
                       {-30.0, 3.5, 12.0, 4.6, 1.8}});
  solve_each_repetition(state, p);
}

void BM_TrackingMpcStep(benchmark::State& state) {
  TrackingMpcParams params = test::tracking_mpc();
  TrackingMpc mpc(params);
  TrackingReference ref;
  for (int k = 0; k <= params.horizon; ++k) {
    ref.s_m.push_back(10.0 * params.dt_s * k);
    ref.v_mps.push_back(10.0);
    ref.a_mps2.push_back(0.0);
    ref.kappa_1pm.push_back(0.01);
  }
  for (auto _ : state) {
    auto cmd = mpc.step(TrackingState{0.3, 9.5, 0.2, 0.01}, ref);
    benchmark::DoNotOptimize(cmd);
  }
}

// One decision of the lane planner (at 1 Hz; issue 37 bounds its p99 at
// 20 ms): `lanes` lanes, `lights` lights ahead, queues in every lane, each
// light with a red and two greens known.
void BM_LanePlannerDecision(benchmark::State& state) {
  const int lanes = static_cast<int>(state.range(0)), lights = static_cast<int>(state.range(1));
  LanePlanInput in;
  in.ego_speed_mps = 11.0;
  in.current_lane = 0;
  in.lane_speed_mps.assign(static_cast<std::size_t>(lanes), 13.9);
  for (int j = 0; j < lights; ++j) {
    PlannedLight l;
    l.stop_line_s_m = 250.0 + 420.0 * j;
    const double red_ends_s = 7.0 * j + 12.0;
    l.green_by_lane.assign(static_cast<std::size_t>(lanes),
                           {{red_ends_s, red_ends_s + 30.0}, {red_ends_s + 80.0, red_ends_s + 110.0}});
    l.known_until_s = red_ends_s + 113.0;
    for (int k = 0; k < lanes; ++k) l.queued_by_lane.push_back(2 * k + j);
    l.blocked_by_lane.assign(static_cast<std::size_t>(lanes), false);
    in.lights.push_back(l);
  }
  LanePlannerParams params = test::lane_planner();
  params.lights = lights;
  for (auto _ : state) {
    auto plan = plan_lanes(in, params, PointMassParams{}, test::paper_energy());
    if (!plan.found) solve_failed(state, "lane planner");
    benchmark::DoNotOptimize(plan);
  }
}

}  // namespace

#define VIL_PER_SOLVE(bm, reps)       \
  BENCHMARK(bm)                       \
      ->Iterations(1)                 \
      ->Repetitions(reps)             \
      ->ReportAggregatesOnly(true)    \
      ->Unit(benchmark::kMillisecond) \
      ->ComputeStatistics("p50", p50) \
      ->ComputeStatistics("p99", p99)

VIL_PER_SOLVE(BM_LaneKeepingCold, 100);
VIL_PER_SOLVE(BM_LaneKeepingWarm, 100);
VIL_PER_SOLVE(BM_LaneKeepingWarmSequence, 80);
VIL_PER_SOLVE(BM_LaneKeepingWarmRandomStarts, 160);
VIL_PER_SOLVE(BM_LaneChange, 50)->Arg(0)->Arg(2)->Arg(6);
VIL_PER_SOLVE(BM_LaneChangeDense, 50);
VIL_PER_SOLVE(BM_LanePlannerDecision, 200)->Args({2, 3})->Args({3, 4});
BENCHMARK(BM_TrackingMpcStep)
    ->Iterations(200)
    ->Repetitions(100)
    ->ReportAggregatesOnly(true)
    ->Unit(benchmark::kMicrosecond)
    ->ComputeStatistics("p50", p50)
    ->ComputeStatistics("p99", p99);

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  if (failed_solves > 0) {
    std::fprintf(stderr, "bench_planner: %d solves failed; the figures above leave them out\n", failed_solves);
    return 1;
  }
  return 0;
}
