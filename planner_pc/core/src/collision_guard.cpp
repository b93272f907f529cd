#include "vil/planner/collision_guard.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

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

// When the ego at its present speed would close the gap to v: to v's rear at
// constant speeds, or to where a braking v will stand, whichever is sooner.
double reach_time_s(const CollisionGuardParams& p, double ego_speed_mps, const ObservedVehicle& v, double gap_m) {
  double t = std::numeric_limits<double>::infinity();
  if (ego_speed_mps > v.speed_mps) {
    t = std::max(gap_m, 0.0) / (ego_speed_mps - v.speed_mps);
  }
  if (v.accel_mps2 < -p.leader_braking_mps2 && ego_speed_mps > 0.0) {
    const double stands_m = gap_m + v.speed_mps * v.speed_mps / (-2.0 * v.accel_mps2);
    t = std::min(t, std::max(stands_m, 0.0) / ego_speed_mps);
  }
  return t;
}

double plan_y_m(const GuardLateralPlan& plan, double lane_width_m, double t_s) {
  const auto& pts = *plan.points;
  const auto after =
      std::upper_bound(pts.begin(), pts.end(), t_s, [](double t, const PlanPoint2& q) { return t < q.t_s; });
  double e_y = pts.back().e_y_m;
  if (after == pts.begin()) {
    e_y = pts.front().e_y_m;
  } else if (after != pts.end()) {
    const auto& a = *(after - 1);
    e_y = a.e_y_m + (after->e_y_m - a.e_y_m) * (t_s - a.t_s) / (after->t_s - a.t_s);
  }
  return (plan.lane_index + 0.5) * lane_width_m + e_y;
}

}  // namespace

GuardDecision guard_acceleration(const CollisionGuardParams& p, const EgoObservation& ego,
                                 const std::vector<ObservedVehicle>& vehicles, double planned_accel_mps2,
                                 const GuardLateralPlan& plan) {
  GuardDecision out{planned_accel_mps2, false};
  const double ego_y = (ego.lane_index + 0.5) * p.lane_width_m + ego.e_y_m;
  const bool planned = plan.points != nullptr && !plan.points->empty();
  const double off_plan_m = planned ? ego_y - plan_y_m(plan, p.lane_width_m, plan.elapsed_s) : 0.0;
  double needed_decel = 0.0;
  for (const auto& v : vehicles) {
    if (v.s_m <= ego.s_m) {
      continue;
    }
    const double gap = v.s_m - ego.s_m - 0.5 * (v.length_m + p.ego_length_m);
    const double needed = needed_decel_mps2(p, ego.speed_mps, v, gap);
    if (needed <= p.comfort_decel_mps2) {
      continue;
    }
    const double y_at_reach =
        planned ? plan_y_m(plan, p.lane_width_m, plan.elapsed_s + reach_time_s(p, ego.speed_mps, v, gap)) + off_plan_m
                : ego_y;
    const double y = (v.lane_index + 0.5) * p.lane_width_m + v.lateral_offset_m;
    if (std::fabs(y - y_at_reach) < 0.5 * (v.width_m + p.ego_width_m) + 0.2) {
      needed_decel = std::max(needed_decel, needed);
    }
  }
  if (needed_decel > p.comfort_decel_mps2) {
    out.accel_mps2 = std::min(planned_accel_mps2, -std::min(needed_decel, p.max_decel_mps2));
    out.intervened = out.accel_mps2 < planned_accel_mps2;
  }
  return out;
}

}  // namespace vil::planner
