#include "vil/planner/collision_guard.hpp"

#include <algorithm>
#include <cmath>

namespace vil::planner {

GuardDecision guard_acceleration(const CollisionGuardParams& p, const EgoObservation& ego,
                                 const std::vector<ObservedVehicle>& vehicles, double planned_accel_mps2) {
  GuardDecision out{planned_accel_mps2, false};
  const double ego_y = (ego.lane_index + 0.5) * p.lane_width_m + ego.e_y_m;
  double needed_decel = 0.0;
  for (const auto& v : vehicles) {
    const double y = (v.lane_index + 0.5) * p.lane_width_m + v.lateral_offset_m;
    const bool overlaps = std::fabs(y - ego_y) < 0.5 * (v.width_m + p.ego_width_m) + 0.2;
    const double gap = v.s_m - ego.s_m - 0.5 * (v.length_m + p.ego_length_m);
    if (!overlaps || v.s_m <= ego.s_m || ego.speed_mps <= v.speed_mps) {
      continue;
    }
    // Stop (or match its speed) with the margin left: v_e^2 - v_f^2 = 2 a (gap - margin).
    const double room = gap - p.margin_m;
    const double closing = ego.speed_mps * ego.speed_mps - v.speed_mps * v.speed_mps;
    needed_decel = std::max(needed_decel, room > 0.0 ? closing / (2.0 * room) : p.max_decel_mps2);
  }
  if (needed_decel > p.comfort_decel_mps2) {
    out.accel_mps2 = std::min(planned_accel_mps2, -std::min(needed_decel, p.max_decel_mps2));
    out.intervened = out.accel_mps2 < planned_accel_mps2;
  }
  return out;
}

}  // namespace vil::planner
