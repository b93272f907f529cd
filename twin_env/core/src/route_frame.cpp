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
  return route_pose(frame, pose.x_m - frame.origin_x_m, pose.y_m - frame.lane0_centre_y_m + 0.5 * frame.lane_width_m,
                    wrap_angle((90.0 - pose.angle_deg) * kPi / 180.0));
}

SumoPose to_sumo(const RouteFrame& frame, double s_m, double y_route_m, double heading_rad) {
  SumoPose p;
  p.x_m = frame.origin_x_m + s_m;
  p.y_m = frame.lane0_centre_y_m + y_route_m - 0.5 * frame.lane_width_m;
  p.angle_deg = std::fmod(90.0 - heading_rad * 180.0 / kPi + 360.0, 360.0);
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
