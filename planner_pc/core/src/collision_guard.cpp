#include "vil/planner/collision_guard.hpp"

#include <algorithm>
#include <cmath>

namespace vil::planner {

namespace {

// The deceleration that brings the ego from v_e to the leader's speed v_f
// (or to a stop behind the point where a braking leader stands) with the
// margin left: v_e^2 - v_f^2 = 2 a (gap - margin).
double needed_decel_mps2(const CollisionGuardParams& p, double ego_speed_mps, const ObservedVehicle& v, double gap_m) {
  const double ve2 = ego_speed_mps * ego_speed_mps;
  const double vf2 = v.speed_mps * v.speed_mps;
  double needed = 0.0;
  if (ego_speed_mps > v.speed_mps) {
    const double room = gap_m - p.margin_m;
    needed = room > 0.0 ? (ve2 - vf2) / (2.0 * room) : p.max_decel_mps2;
  }
  if (v.accel_mps2 < -p.leader_braking_mps2) {
    const double room = gap_m + vf2 / (-2.0 * v.accel_mps2) - p.margin_m;
    needed = std::max(needed, room > 0.0 ? ve2 / (2.0 * room) : p.max_decel_mps2);
  }
  return needed;
}

}  // namespace

GuardDecision guard_acceleration(const CollisionGuardParams& p, const EgoObservation& ego,
                                 const std::vector<ObservedVehicle>& vehicles, double planned_accel_mps2) {
  GuardDecision out{planned_accel_mps2, false};
  const double ego_y = (ego.lane_index + 0.5) * p.lane_width_m + ego.e_y_m;
  double needed_decel = 0.0;
  for (const auto& v : vehicles) {
    const double y = (v.lane_index + 0.5) * p.lane_width_m + v.lateral_offset_m;
    const bool overlaps = std::fabs(y - ego_y) < 0.5 * (v.width_m + p.ego_width_m) + 0.2;
    if (!overlaps || v.s_m <= ego.s_m) {
      continue;
    }
    const double gap = v.s_m - ego.s_m - 0.5 * (v.length_m + p.ego_length_m);
    needed_decel = std::max(needed_decel, needed_decel_mps2(p, ego.speed_mps, v, gap));
  }
  if (needed_decel > p.comfort_decel_mps2) {
    out.accel_mps2 = std::min(planned_accel_mps2, -std::min(needed_decel, p.max_decel_mps2));
    out.intervened = out.accel_mps2 < planned_accel_mps2;
  }
  return out;
}

}  // namespace vil::planner
