#include <gtest/gtest.h>

#include <cmath>

#include "vil/planner/road_profile.hpp"

using vil::planner::CurveSpeedParams;
using vil::planner::RoadProfile;

namespace {

// Straight, then a curve of radius 20 m from s = 100 m to 130 m, straight again.
RoadProfile curve_at_100m() {
  RoadProfile road;
  road.spacing_m = 1.0;
  road.curvature_1pm.assign(300, 0.0);
  for (std::size_t k = 100; k <= 130; ++k) road.curvature_1pm[k] = 1.0 / 20.0;
  return road;
}

const CurveSpeedParams kCurves{2.5, 1.0, 150.0};

}  // namespace

TEST(RoadProfile, CurvatureIsInterpolatedAndHeldBeyondTheEnds) {
  RoadProfile road;
  road.spacing_m = 2.0;
  road.curvature_1pm = {0.0, 0.01, 0.03};
  EXPECT_DOUBLE_EQ(road.curvature_at(1.0), 0.005);
  EXPECT_DOUBLE_EQ(road.curvature_at(3.0), 0.02);
  EXPECT_DOUBLE_EQ(road.curvature_at(-5.0), 0.0);
  EXPECT_DOUBLE_EQ(road.curvature_at(50.0), 0.03);
  EXPECT_EQ(RoadProfile{}.curvature_at(10.0), 0.0);
}

TEST(RoadProfile, TheRoadsCurvatureIsAddedToTheReferenceAndAStraightRoadAddsNothing) {
  vil::planner::TrackingReference ref;
  ref.s_m = {90.0, 100.0, 110.0};
  ref.kappa_1pm = {-0.0, 0.001, 0.002};
  vil::planner::add_road_curvature(ref, curve_at_100m());
  EXPECT_TRUE(std::signbit(ref.kappa_1pm[0])) << "untouched where the road is straight";
  EXPECT_DOUBLE_EQ(ref.kappa_1pm[1], 0.001 + 0.05);
  EXPECT_DOUBLE_EQ(ref.kappa_1pm[2], 0.002 + 0.05);
}

TEST(RoadProfile, ACurveAheadCapsTheSpeedSoThatTheCarCanSlowToItsOwn) {
  const RoadProfile road = curve_at_100m();
  const double in_curve = std::sqrt(2.5 * 20.0);
  EXPECT_NEAR(vil::planner::curve_speed_cap_mps(road, 110.0, kCurves), in_curve, 1e-9);
  // 50 m before it: the speed from which 1 m/s^2 brings the car down to the curve's.
  EXPECT_NEAR(vil::planner::curve_speed_cap_mps(road, 50.0, kCurves), std::sqrt(in_curve * in_curve + 2.0 * 50.0),
              1e-9);
  EXPECT_TRUE(std::isinf(vil::planner::curve_speed_cap_mps(road, 140.0, kCurves))) << "past the curve";
  EXPECT_TRUE(std::isinf(vil::planner::curve_speed_cap_mps(RoadProfile{}, 0.0, kCurves)));
}

TEST(RoadProfile, TheFewestLanesAlongAStretchAreCountedAndNoMapMeansNoLimit) {
  RoadProfile road;
  road.spacing_m = 1.0;
  road.lane_count = {1, 1, 2, 2, 2, 3, 3, 1};
  EXPECT_EQ(road.min_lane_count(2.0, 4.5), 2);
  EXPECT_EQ(road.min_lane_count(2.0, 7.0), 1);
  EXPECT_EQ(road.min_lane_count(5.0, 6.9), 3);
  EXPECT_EQ(road.min_lane_count(-10.0, 0.5), 1);
  EXPECT_EQ(RoadProfile{}.min_lane_count(0.0, 100.0), std::numeric_limits<int>::max());
}
