// The experiment's figures of one run, on hand-made samples whose answers
// follow from the definitions (issue 7).
#include <gtest/gtest.h>

#include <cmath>

#include "run_metrics.hpp"

namespace f = vil::front;

namespace {

// 100 s at 10 Hz: cruise at 10 m/s, two stops (3 s and 0.8 s at standstill), a lane change at 50 s.
f::MetricsInputs drive() {
  f::MetricsInputs in;
  double s = 0.0;
  for (int k = 0; k <= 1000; ++k) {
    const double t = 0.1 * k;
    double v = 10.0;
    if (t >= 20.0 && t < 23.0) v = 0.0;  // a full stop
    if (t >= 70.0 && t < 70.8) v = 0.2;  // too short to count
    s += 0.1 * v;
    in.ego.push_back({t, s, v, t < 50.0 ? 0 : 1});
    in.energy.push_back({t, 10'000.0, 2'000.0});  // 12 kW
    in.torque.push_back({t, 100.0, v});
  }
  return in;
}

}  // namespace

TEST(RunMetrics, StopsNeedOneSecondBelowHalfAMetrePerSecond) {
  EXPECT_EQ(f::compute_run_metrics(drive()).full_stops, 1);
}

TEST(RunMetrics, DistanceTimeEnergyAndMpgeFollowTheirDefinitions) {
  const auto m = f::compute_run_metrics(drive());
  EXPECT_NEAR(m.travel_time_s, 100.0, 1e-9);
  EXPECT_NEAR(m.distance_m, 10.0 * 96.2 + 0.2 * 0.8, 1.5);  // 3 s stopped, 0.8 s creeping
  EXPECT_NEAR(m.energy_kwh, 12'000.0 * 100.0 / 3.6e6, 1e-6);
  EXPECT_NEAR(m.mpge, (m.distance_m / 1609.344) / (m.energy_kwh / 33.7), 1e-9);
}

TEST(RunMetrics, AnEngineStartIsFuelFlowRisingFromZero) {
  auto in = drive();
  EXPECT_EQ(f::compute_run_metrics(in).engine_starts, 1);  // burning fuel from the first sample
  for (auto& e : in.energy) {
    const bool engine_off = (e.t_s > 10.0 && e.t_s < 30.0) || (e.t_s > 60.0 && e.t_s < 60.15);
    e.fuel_power_w = engine_off ? 0.0 : e.fuel_power_w;
  }
  EXPECT_EQ(f::compute_run_metrics(in).engine_starts, 3);  // and after each of the two spells off
  for (auto& e : in.energy) e.fuel_power_w = 0.0;
  EXPECT_EQ(f::compute_run_metrics(in).engine_starts, 0);  // all electric
}

TEST(RunMetrics, ModelEnergyIsTheClippedTwoParameterCost) {
  // c1 T v + c2 v with T = 100 N m: 4.47 * 100 * 10 + 1522.23 * 10 W while moving; 0 at standstill.
  const double moving_w = 4.47 * 100.0 * 10.0 + 1522.23 * 10.0;
  std::vector<f::TorqueSample> braking = {{0.0, -5000.0, 10.0}, {1.0, -5000.0, 10.0}};
  EXPECT_DOUBLE_EQ(f::model_energy_j(braking, 4.47, 1522.23), 0.0);  // clipped at zero, never negative
  const auto m = f::compute_run_metrics(drive());
  EXPECT_NEAR(m.model_energy_kwh * 3.6e6, moving_w * 96.2 + (4.47 * 100 * 0.2 + 1522.23 * 0.2) * 0.8, moving_w * 0.2);
}

TEST(RunMetrics, ALaneChangeCountsOnceTheEgoHeldTheNewLaneForASecond) {
  auto in = drive();
  EXPECT_EQ(f::compute_run_metrics(in).lane_changes, 1);
  in.ego[300].lane_index = 1;  // a 0.1 s flicker of the lane estimate
  EXPECT_EQ(f::compute_run_metrics(in).lane_changes, 1);
}

TEST(RunMetrics, MinimumGapIsBumperToBumperInTheEgosLaneOnly) {
  auto in = drive();
  EXPECT_LT(f::compute_run_metrics(in).min_gap_m, 0.0);  // nobody around
  const double s_ego_10 = in.ego[100].s_m;
  in.neighbours.push_back({10.0, s_ego_10 + 20.0, 4.0, 0});  // same lane, 20 m centre to centre
  in.neighbours.push_back({10.0, s_ego_10 + 5.0, 4.0, 1});   // closer, but in the other lane
  EXPECT_NEAR(f::compute_run_metrics(in).min_gap_m, 20.0 - 0.5 * (4.0 + 4.6), 1e-9);
  in.neighbours.push_back({10.0, s_ego_10 - 9.0, 4.0, 0});  // a follower, closer than the car ahead
  const auto m = f::compute_run_metrics(in);
  EXPECT_NEAR(m.min_gap_m, 9.0 - 0.5 * (4.0 + 4.6), 1e-9);
  EXPECT_NEAR(m.min_gap_ahead_m, 20.0 - 0.5 * (4.0 + 4.6), 1e-9);
}

TEST(RunMetrics, EachEntryIntoFailsafeCountsOnce) {
  auto in = drive();
  in.failsafe = {false, true, true, false, true};
  EXPECT_EQ(f::compute_run_metrics(in).failsafe_activations, 2);
}

TEST(RunMetrics, PlansByTheBackupAndEmergencyStopsAreCounted) {
  auto in = drive();
  in.plans = {{false, false}, {true, false}, {true, false}, {false, true}};
  const auto m = f::compute_run_metrics(in);
  EXPECT_EQ(m.lane_change_failures, 2);
  EXPECT_EQ(m.emergency_stop_plans, 1);
}

TEST(RunMetrics, StopsAndLaneChangesAreLocatedWhereTheyHappened) {
  const auto m = f::compute_run_metrics(drive());
  ASSERT_EQ(m.stops.size(), 1U);
  EXPECT_NEAR(m.stops[0].t_s, 20.0, 0.11);        // the stop began at 20 s ...
  EXPECT_NEAR(m.stops[0].s_m, 10.0 * 20.0, 1.5);  // ... at 200 m, where the ego then stood
  ASSERT_EQ(m.lane_change_points.size(), 1U);
  EXPECT_NEAR(m.lane_change_points[0].t_s, 50.0, 0.11);
  EXPECT_EQ(m.lane_change_points[0].lane_index, 1);
  EXPECT_NEAR(m.lane_change_points[0].s_m, 10.0 * 47.0, 1.5);  // 3 s of the first 50 at standstill
}

TEST(RunTrace, SamplesTheEgoAtThePeriodWithTheEnergySoFar) {
  const auto trace = f::run_trace(drive(), 1.0);
  ASSERT_EQ(trace.size(), 101U);  // 0, 1, ..., 100 s from 10 Hz samples
  EXPECT_NEAR(trace[10].t_s, 10.0, 1e-9);
  EXPECT_NEAR(trace[10].energy_kwh, 12'000.0 * 10.0 / 3.6e6, 1e-9);  // 12 kW for 10 s
  EXPECT_NEAR(trace.back().energy_kwh, f::compute_run_metrics(drive()).energy_kwh, 1e-9);
  EXPECT_EQ(trace[60].lane_index, 1);
  for (std::size_t i = 1; i < trace.size(); ++i) EXPECT_GE(trace[i].s_m, trace[i - 1].s_m);
}

TEST(SignalIntervals, ConsecutiveSamplesInOnePhaseMakeOneIntervalPerSignal) {
  std::vector<f::SignalSample> samples;
  for (int k = 0; k < 100; ++k) {  // 10 s at 10 Hz; I1 red for its first 3 s, I2 green throughout
    const double t = 0.1 * k;
    samples.push_back({t, "I1/2", 300.0, t < 3.0 ? "red" : "green"});
    samples.push_back({t, "I2/2", 800.0, "green"});
  }
  const auto intervals = f::signal_intervals(samples);
  ASSERT_EQ(intervals.size(), 3U);
  EXPECT_EQ(intervals[0].signal, "I1/2");
  EXPECT_EQ(intervals[0].phase, "red");
  EXPECT_NEAR(intervals[0].start_s, 0.0, 1e-9);
  EXPECT_NEAR(intervals[0].end_s, 3.0, 1e-9) << "a phase lasts until the next sample shows another";
  EXPECT_EQ(intervals[1].phase, "green");
  EXPECT_NEAR(intervals[1].start_s, 3.0, 1e-9);
  EXPECT_NEAR(intervals[1].end_s, 9.9, 1e-9);
  EXPECT_EQ(intervals[2].signal, "I2/2");
  EXPECT_DOUBLE_EQ(intervals[2].stop_line_s_m, 800.0);
}

TEST(PairedChange, DifferencesAreTakenSeedBySeedOnTheSeedsBothRan) {
  const std::vector<f::SeedFigure> baseline{{1, 30.0}, {2, 34.0}, {3, 32.0}, {5, 40.0}};
  const std::vector<f::SeedFigure> proposed{{3, 33.0}, {1, 31.0}, {2, 33.0}, {4, 50.0}};
  const auto c = f::paired_change(baseline, proposed, true);
  EXPECT_EQ(c.seeds, 3U) << "seeds 4 and 5 ran in one strategy only";
  EXPECT_NEAR(c.mean, (1.0 - 1.0 + 1.0) / 3.0, 1e-12);
  EXPECT_NEAR(c.sd, std::sqrt(((2.0 / 3) * (2.0 / 3) * 2 + (4.0 / 3) * (4.0 / 3)) / 2.0), 1e-12);
  EXPECT_EQ(c.better, 2U);
  EXPECT_EQ(c.worse, 1U);
}

TEST(PairedChange, LowerIsBetterCountsTheOtherWayAndAnEqualSeedIsNeither) {
  const std::vector<f::SeedFigure> baseline{{1, 9.0}, {2, 7.0}, {3, 8.0}};
  const std::vector<f::SeedFigure> proposed{{1, 8.0}, {2, 7.0}, {3, 10.0}};
  const auto stops = f::paired_change(baseline, proposed, false);
  EXPECT_EQ(stops.better, 1U) << "seed 1: one stop fewer";
  EXPECT_EQ(stops.worse, 1U) << "seed 3: two more";
  EXPECT_NEAR(stops.mean, 1.0 / 3.0, 1e-12);
}

TEST(PairedChange, WithoutACommonSeedThereIsNoChange) {
  const auto none = f::paired_change({{1, 1.0}}, {{2, 2.0}}, true);
  EXPECT_EQ(none.seeds, 0U);
  EXPECT_EQ(none.better + none.worse, 0U);
  const auto one = f::paired_change({{1, 1.0}}, {{1, 3.0}}, true);
  EXPECT_EQ(one.seeds, 1U);
  EXPECT_DOUBLE_EQ(one.mean, 2.0);
  EXPECT_DOUBLE_EQ(one.sd, 0.0) << "one seed has no spread";
}

TEST(PairedChange, ADifferenceWithinTheSameBandIsNeitherBetterNorWorse) {
  const auto c = f::paired_change({{1, 803.2}, {2, 700.0}}, {{1, 803.6}, {2, 690.0}}, false, 0.5);
  EXPECT_EQ(c.better, 1U) << "seed 2: 10 s shorter";
  EXPECT_EQ(c.worse, 0U) << "seed 1: 0.4 s longer, within the band";
}
