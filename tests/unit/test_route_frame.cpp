#include <gtest/gtest.h>

#include <cmath>

#include "vil/twin/route_frame.hpp"

using vil::twin::RouteFrame;

namespace {

// The corridor networks: lane 0 centre at y = -5.25, lanes 3.5 m wide, route starting at x = 0.
const RouteFrame kFrame{0.0, -5.25, 3.5, 2, 4000.0};

}  // namespace

TEST(RouteFrame, SumoPoseMapsToRouteSLaneAndOffset) {
  const auto r = vil::twin::to_route(kFrame, {120.0, -1.25, 90.0});
  EXPECT_DOUBLE_EQ(r.s_m, 120.0);
  EXPECT_DOUBLE_EQ(r.y_route_m, 5.75);
  EXPECT_EQ(r.lane_index, 1);
  EXPECT_NEAR(r.lateral_offset_m, 0.5, 1e-12);
  EXPECT_NEAR(r.heading_rad, 0.0, 1e-12);
}

TEST(RouteFrame, RoundTripKeepsPoseAndNavigationalAngle) {
  const auto p = vil::twin::to_sumo(kFrame, 300.0, 1.0, 0.1);
  EXPECT_NEAR(p.angle_deg, 90.0 - 0.1 * 180.0 / M_PI, 1e-9);
  const auto r = vil::twin::to_route(kFrame, p);
  EXPECT_NEAR(r.s_m, 300.0, 1e-9);
  EXPECT_NEAR(r.y_route_m, 1.0, 1e-9);
  EXPECT_NEAR(r.heading_rad, 0.1, 1e-9);
  EXPECT_EQ(r.lane_index, 0);
}

TEST(RouteFrame, CrossTrafficAndSideStreetsAreNotOnTheCorridor) {
  EXPECT_FALSE(vil::twin::corridor_pose(kFrame, {380.0, -3.0, 180.0}, 1.05).has_value());  // southbound in the junction
  EXPECT_FALSE(vil::twin::corridor_pose(kFrame, {380.0, 60.0, 90.0}, 1.05).has_value());   // north of the corridor
  EXPECT_FALSE(vil::twin::corridor_pose(kFrame, {200.0, -5.25, 270.0}, 1.05).has_value());  // wrong way
  const auto on = vil::twin::corridor_pose(kFrame, {200.0, -5.25, 100.0}, 1.05);
  ASSERT_TRUE(on.has_value());
  EXPECT_EQ(on->lane_index, 0);
}
