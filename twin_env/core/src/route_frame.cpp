#include "vil/twin/route_frame.hpp"

#include <algorithm>
#include <cmath>

namespace vil::twin {

namespace {

constexpr double kPi = 3.14159265358979323846;

double wrap_angle(double a) {
  return std::remainder(a, 2.0 * kPi);
}

}  // namespace

RoutePose route_pose(const RouteFrame& frame, double s_m, double y_route_m, double heading_rad) {
  RoutePose r;
  r.s_m = s_m;
  r.y_route_m = y_route_m;
  r.heading_rad = heading_rad;
  const int lane = static_cast<int>(std::floor(r.y_route_m / frame.lane_width_m));
  r.lane_index = std::clamp(lane, 0, frame.lane_count - 1);
  r.lateral_offset_m = r.y_route_m - (r.lane_index + 0.5) * frame.lane_width_m;
  return r;
}

RoutePose to_route(const RouteFrame& frame, const SumoPose& pose) {
  const auto on_line = frame.lane0_centre.project({pose.x_m, pose.y_m});
  const double map_heading = (90.0 - pose.angle_deg) * kPi / 180.0;
  return route_pose(frame, on_line.s_m, on_line.d_m + 0.5 * frame.lane_width_m,
                    wrap_angle(map_heading - frame.lane0_centre.heading_rad(on_line.s_m)));
}

double map_heading_rad(const RouteFrame& frame, double s_m, double heading_rad) {
  return heading_rad + frame.lane0_centre.heading_rad(s_m);
}

// The lane-0 centre's point at y_route, then half a lane back to the right:
// on a straight line along +x this is (x0 + s, (y0 + y_route) − w/2) exactly.
SumoPose to_sumo(const RouteFrame& frame, double s_m, double y_route_m, double heading_rad) {
  const Point2 at = frame.lane0_centre.to_xy(s_m, y_route_m);
  const double road = frame.lane0_centre.heading_rad(s_m);
  const double half = 0.5 * frame.lane_width_m;
  SumoPose p;
  p.x_m = at.x_m + half * std::sin(road);
  p.y_m = at.y_m - half * std::cos(road);
  p.angle_deg = std::fmod(90.0 - (heading_rad + road) * 180.0 / kPi + 360.0, 360.0);
  return p;
}

std::optional<RoutePose> corridor_pose(const RouteFrame& frame, const SumoPose& pose, double max_heading_error_rad) {
  const RoutePose r = to_route(frame, pose);
  const bool on_lanes = r.y_route_m >= 0.0 && r.y_route_m <= frame.lane_count * frame.lane_width_m;
  if (!on_lanes || std::fabs(r.heading_rad) > max_heading_error_rad) {
    return std::nullopt;
  }
  return r;
}

}  // namespace vil::twin
