// The planner snapshot has one writer and one reader: what the writer
// writes, the reader reads back equal, each number exactly; a bad value is
// refused naming its key.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include "planner_snapshot.hpp"

namespace {

namespace pn = vil::planner_node;
namespace vp = vil::planner;

std::string write_temp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

pn::PlannerSnapshot sample_snapshot() {
  pn::PlannerSnapshot s;
  s.strategy = vp::Strategy::kLanePlanner;
  s.road = vp::RoadGeometry{3, 3.25, 0.1 + 0.2 + 13.0};
  s.inputs.time_s = 123.456789012345;
  s.inputs.ego = {1000.0 / 3.0, 9.87654321, -0.1, 1e-9, 2, -123.4, 0.0};
  s.inputs.vehicles.push_back({0, 1095.0, 0.25, 0.0, 4.6, 1.8, -2.5, vp::TurnSignal::kLeft});
  s.inputs.vehicles.push_back({2, 960.0 + 1.0 / 7.0, 0.0, 10.0, 12.0, 2.5, 0.0, vp::TurnSignal::kHazard});
  vp::ObservedSignal red;
  red.stop_line_s_m = 1120.0;
  red.lane_indices = {0, 1};
  red.phase = vp::LightPhase::kRed;
  red.remaining_s = 12.0 / 7.0;
  red.next_phases = {{vp::LightPhase::kGreen, 27.0}, {vp::LightPhase::kYellow, 3.0}};
  vp::ObservedSignal green;
  green.stop_line_s_m = 1500.5;
  green.lane_indices = {2};
  green.phase = vp::LightPhase::kGreen;
  green.remaining_s = 0.0;
  green.green_elapsed_s = 4.0 / 3.0;
  s.inputs.signals = {red, green};
  return s;
}

void expect_equal(const pn::PlannerSnapshot& a, const pn::PlannerSnapshot& b) {
  EXPECT_EQ(a.strategy, b.strategy);
  ASSERT_EQ(a.road.has_value(), b.road.has_value());
  if (a.road) {
    EXPECT_EQ(a.road->lane_count, b.road->lane_count);
    EXPECT_EQ(a.road->lane_width_m, b.road->lane_width_m);
    EXPECT_EQ(a.road->speed_limit_mps, b.road->speed_limit_mps);
  }
  EXPECT_EQ(a.inputs.time_s, b.inputs.time_s);
  const auto& e = a.inputs.ego;
  const auto& f = b.inputs.ego;
  EXPECT_EQ(std::make_tuple(e.s_m, e.speed_mps, e.e_y_m, e.e_psi_rad, e.lane_index, e.torque_nm, e.curvature_1pm),
            std::make_tuple(f.s_m, f.speed_mps, f.e_y_m, f.e_psi_rad, f.lane_index, f.torque_nm, f.curvature_1pm));
  ASSERT_EQ(a.inputs.vehicles.size(), b.inputs.vehicles.size());
  for (std::size_t i = 0; i < a.inputs.vehicles.size(); ++i) {
    const auto& v = a.inputs.vehicles[i];
    const auto& w = b.inputs.vehicles[i];
    EXPECT_EQ(std::make_tuple(v.lane_index, v.s_m, v.lateral_offset_m, v.speed_mps, v.length_m, v.width_m, v.accel_mps2,
                              v.turn_signal),
              std::make_tuple(w.lane_index, w.s_m, w.lateral_offset_m, w.speed_mps, w.length_m, w.width_m, w.accel_mps2,
                              w.turn_signal))
        << "vehicle " << i;
  }
  ASSERT_EQ(a.inputs.signals.size(), b.inputs.signals.size());
  for (std::size_t i = 0; i < a.inputs.signals.size(); ++i) {
    const auto& s = a.inputs.signals[i];
    const auto& t = b.inputs.signals[i];
    EXPECT_EQ(std::make_tuple(s.stop_line_s_m, s.lane_indices, s.phase, s.remaining_s, s.green_elapsed_s),
              std::make_tuple(t.stop_line_s_m, t.lane_indices, t.phase, t.remaining_s, t.green_elapsed_s))
        << "signal " << i;
    ASSERT_EQ(s.next_phases.size(), t.next_phases.size()) << "signal " << i;
    for (std::size_t k = 0; k < s.next_phases.size(); ++k) {
      EXPECT_EQ(s.next_phases[k].phase, t.next_phases[k].phase);
      EXPECT_EQ(s.next_phases[k].duration_s, t.next_phases[k].duration_s);
    }
  }
}

TEST(PlannerSnapshot, WhatTheWriterWritesTheReaderReadsBackExactly) {
  const auto written = sample_snapshot();
  const auto yaml = pn::planner_snapshot_yaml(written, "a test's snapshot");
  EXPECT_EQ(yaml.rfind("# a test's snapshot", 0), 0U) << yaml;
  const auto read = pn::read_planner_snapshot(write_temp("snapshot_round_trip.yaml", yaml));
  ASSERT_TRUE(read.ok()) << read.error().message << "\n" << yaml;
  expect_equal(written, read.value());
}

TEST(PlannerSnapshot, WithoutARoadItIsThePlannerConfigurationsAndLanesUpToTheMostARoadHas) {
  auto written = sample_snapshot();
  written.road.reset();
  written.inputs.vehicles[1].lane_index = pn::kMaxLaneCount - 1;
  const auto yaml = pn::planner_snapshot_yaml(written, "no road");
  EXPECT_EQ(yaml.find("road:"), std::string::npos) << yaml;
  const auto read = pn::read_planner_snapshot(write_temp("snapshot_no_road.yaml", yaml));
  ASSERT_TRUE(read.ok()) << read.error().message;
  expect_equal(written, read.value());
}

TEST(PlannerSnapshot, ALaneBeyondItsRoadIsRefusedNamingTheKeyAndTheValue) {
  auto written = sample_snapshot();
  written.inputs.vehicles[1].lane_index = 3;
  const auto read = pn::read_planner_snapshot(
      write_temp("snapshot_bad_lane.yaml", pn::planner_snapshot_yaml(written, "lane 3 of a 3-lane road")));
  ASSERT_FALSE(read.ok());
  EXPECT_NE(read.error().message.find("vehicles[1].lane_index"), std::string::npos) << read.error().message;
  EXPECT_NE(read.error().message.find("3"), std::string::npos) << read.error().message;
}

TEST(PlannerSnapshot, AnUnknownKeyIsRefused) {
  const auto yaml = pn::planner_snapshot_yaml(sample_snapshot(), "with a stray key") + "weather: rain\n";
  const auto read = pn::read_planner_snapshot(write_temp("snapshot_stray.yaml", yaml));
  ASSERT_FALSE(read.ok());
  EXPECT_NE(read.error().message.find("unknown key 'weather'"), std::string::npos) << read.error().message;
}

}  // namespace
