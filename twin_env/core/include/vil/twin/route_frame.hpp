#pragma once

#include <optional>

#include "vil/twin/reference_line.hpp"

namespace vil::twin {

// The route's Frenet frame: s is the station along the centre line of the
// route's lane 0 (its rightmost), y_route the lateral position measured from
// the right edge of lane 0 (left positive), as the virtual vehicle and the
// planner use them. Headings in the frame are relative to the road's (the
// smoothed heading of the centre line at s). SUMO angles are navigational
// degrees (0 = north, clockwise); headings here are mathematical radians
// (0 = +x, CCW).
struct RouteFrame {
  ReferenceLine lane0_centre;
  double lane_width_m = 3.5;
  int lane_count = 2;
  double length_m = 0.0;
};

struct RoutePose {
  double s_m = 0.0;
  double y_route_m = 0.0;
  double heading_rad = 0.0;
  int lane_index = 0;
  double lateral_offset_m = 0.0;  // from the centre of lane_index, left positive
};

struct SumoPose {
  double x_m = 0.0;
  double y_m = 0.0;
  double angle_deg = 90.0;
};

// The lane and the offset from its centre of a route-frame position.
RoutePose route_pose(const RouteFrame& frame, double s_m, double y_route_m, double heading_rad);
RoutePose to_route(const RouteFrame& frame, const SumoPose& pose);
SumoPose to_sumo(const RouteFrame& frame, double s_m, double y_route_m, double heading_rad);
// The heading in SUMO's plane (mathematical radians) of a route-frame heading at s.
double map_heading_rad(const RouteFrame& frame, double s_m, double heading_rad);

// The corridor lane a SUMO vehicle occupies, or nothing when it is off the
// corridor's lanes or not heading along it (cross traffic, side streets).
std::optional<RoutePose> corridor_pose(const RouteFrame& frame, const SumoPose& pose, double max_heading_error_rad);

}  // namespace vil::twin
