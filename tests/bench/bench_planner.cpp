// Solve-time benchmarks of the planner cores. Each repetition is a single
// solve, so the p50/p99 statistics over repetitions are per-solve figures.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <utility>
#include <vector>

#include "vil/planner/lane_change.hpp"
#include "vil/planner/lane_keeping.hpp"
#include "vil/planner/tracking_mpc.hpp"

using namespace vil::planner;

namespace {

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

LaneKeepingProblem lk_problem(double s0, double v0, double front_s) {
  LaneKeepingProblem p;
  p.s0_m = s0;
  p.v0_mps = v0;
  p.front = FrontVehiclePrediction{front_s, 8.0};
  p.v_ref_mps = flow_speed_reference(13.9, p.front, s0, 150.0);
  return p;
}

void BM_LaneKeepingCold(benchmark::State& state) {
  LaneKeepingPlanner planner;
  for (auto _ : state) {
    auto sol = planner.solve_cold(lk_problem(0.0, 12.0, 60.0));
    benchmark::DoNotOptimize(sol);
    state.counters["ipopt_iterations"] = sol.nlp.iterations;
    if (!sol.ok()) state.SkipWithError("LK cold solve failed");
  }
}

void BM_LaneKeepingWarm(benchmark::State& state) {
  LaneKeepingPlanner warmed;
  const auto first = warmed.solve_cold(lk_problem(0.0, 12.0, 60.0));
  const auto next = lk_problem(first.s_m[10], first.v_mps[10], 60.0 + 8.0);
  for (auto _ : state) {
    state.PauseTiming();
    LaneKeepingPlanner planner = warmed;
    state.ResumeTiming();
    auto sol = planner.solve(next, 10);
    benchmark::DoNotOptimize(sol);
    state.counters["ipopt_iterations"] = sol.nlp.iterations;
    if (!sol.ok()) state.SkipWithError("LK warm solve failed");
  }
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
    if (!sol.ok()) state.SkipWithError("LC solve failed");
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
  TrackingMpcParams params;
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
VIL_PER_SOLVE(BM_LaneChange, 50)->Arg(0)->Arg(2)->Arg(6);
VIL_PER_SOLVE(BM_LaneChangeDense, 50);
BENCHMARK(BM_TrackingMpcStep)
    ->Iterations(200)
    ->Repetitions(100)
    ->ReportAggregatesOnly(true)
    ->Unit(benchmark::kMicrosecond)
    ->ComputeStatistics("p50", p50)
    ->ComputeStatistics("p99", p99);

BENCHMARK_MAIN();
