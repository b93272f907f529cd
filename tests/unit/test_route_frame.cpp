#include <gtest/gtest.h>

#include <cmath>

#include "vil/twin/route_frame.hpp"
#include "vil/twin/virtual_vehicle.hpp"

using vil::twin::RouteFrame;

namespace {

// The corridor networks: lane 0 centre at y = -5.25, lanes 3.5 m wide, route starting at x = 0.
RouteFrame corridor() {
  auto line = vil::twin::ReferenceLine::from_points({{0.0, -5.25}, {1000.0, -5.25}, {4000.0, -5.25}}, 5.0);
  EXPECT_TRUE(line.ok());
  return {line.value(), 3.5, 2, 4000.0};
}

const RouteFrame kFrame = corridor();

// Lane 0's centre on a quarter circle of radius 200 m turning left from heading +x.
RouteFrame left_curve() {
  std::vector<vil::twin::Point2> arc;
  for (int k = 0; k <= 157; ++k) {
    const double a = k * 0.01;
    arc.push_back({200.0 * std::sin(a), 200.0 - 200.0 * std::cos(a)});
  }
  auto line = vil::twin::ReferenceLine::from_points(arc, 5.0);
  EXPECT_TRUE(line.ok());
  return {line.value(), 3.5, 2, 300.0};
}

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

TEST(RouteFrame, OnAStraightCorridorTheMappingIsTheCoordinatesOwnDifference) {
  const auto p = vil::twin::to_sumo(kFrame, 1234.567, 5.1, 0.0);
  EXPECT_EQ(p.x_m, 0.0 + 1234.567);
  EXPECT_EQ(p.y_m, (-5.25 + 5.1) - 1.75);
  const auto r = vil::twin::to_route(kFrame, {2345.678, -1.3, 90.0});
  EXPECT_EQ(r.s_m, 2345.678 - 0.0);
  EXPECT_EQ(r.y_route_m, (-1.3 - -5.25) + 1.75);
}

TEST(RouteFrame, OnACurveTheLaneAndTheHeadingAreTheRoadsOwn) {
  const RouteFrame curve = left_curve();
  // A car in the middle of lane 1, 60 m into the curve, heading along the road there.
  const double a = 60.0 / 200.0;
  const double r_m = 200.0 - 3.5;
  const vil::twin::SumoPose car{r_m * std::sin(a), 200.0 - r_m * std::cos(a), 90.0 - a * 180.0 / M_PI};
  const auto on = vil::twin::corridor_pose(curve, car, 1.05);
  ASSERT_TRUE(on.has_value());
  EXPECT_EQ(on->lane_index, 1);
  EXPECT_NEAR(on->s_m, 60.0, 0.01);
  EXPECT_NEAR(on->lateral_offset_m, 0.0, 0.01);
  EXPECT_NEAR(on->heading_rad, 0.0, 1e-3);
  const auto back = vil::twin::to_sumo(curve, on->s_m, on->y_route_m, on->heading_rad);
  EXPECT_NEAR(back.x_m, car.x_m, 1e-6);
  EXPECT_NEAR(back.y_m, car.y_m, 1e-6);
  EXPECT_NEAR(back.angle_deg, car.angle_deg, 1e-6);
}

TEST(RouteFrame, CrossTrafficAndSideStreetsAreNotOnTheCorridor) {
  EXPECT_FALSE(vil::twin::corridor_pose(kFrame, {380.0, -3.0, 180.0}, 1.05).has_value());  // southbound in the junction
  EXPECT_FALSE(vil::twin::corridor_pose(kFrame, {380.0, 60.0, 90.0}, 1.05).has_value());   // north of the corridor
  EXPECT_FALSE(vil::twin::corridor_pose(kFrame, {200.0, -5.25, 270.0}, 1.05).has_value());  // wrong way
  const auto on = vil::twin::corridor_pose(kFrame, {200.0, -5.25, 100.0}, 1.05);
  ASSERT_TRUE(on.has_value());
  EXPECT_EQ(on->lane_index, 0);
}

// The twin's car in a route frame on an arc: steered at the arc's own
// curvature it keeps its lateral place and its heading along the road.
TEST(RouteFrame, ACarSteeredAtTheRoadsCurvatureStaysInItsLane) {
  vil::twin::VehicleParams p;
  vil::twin::VirtualVehicle car(p);
  vil::twin::VehicleTruth start;
  start.y_m = 5.25;  // lane 1's centre; the frame's line (lane 0's centre) at y = 1.75
  start.speed_mps = 10.0;
  const double kappa = 1.0 / 100.0;
  const double radius_m = 1.0 / kappa - (5.25 - 1.75);  // the car's own radius, inside the line
  const double angle = std::atan(p.wheelbase_m / radius_m);
  start.road_wheel_angle_rad = angle;
  start.wheel_torque_nm = car.resistance_force_n(10.0) * p.wheel_radius_m;
  car.reset(start);
  for (int k = 0; k < 20000; ++k) {
    car.step(0.001, car.resistance_force_n(car.state().speed_mps) * p.wheel_radius_m, angle, {kappa, 1.75});
  }
  EXPECT_NEAR(car.state().y_m, 5.25, 0.05);
  EXPECT_NEAR(car.state().heading_rad, 0.0, 0.005);
  // 200 m along its own radius is this far along the line's.
  EXPECT_NEAR(car.state().x_m, car.state().speed_mps * 20.0 / (1.0 - kappa * 3.5), 5.0);
}
