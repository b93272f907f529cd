#include "vil/planner/cruise_plan.hpp"

#include <algorithm>
#include <cmath>

namespace vil::planner {

SpeedPlan plan_cruise(const EgoState& ego, double v_ref_mps, const CruiseLimits& limits) {
  SpeedPlan plan{};
  double s = ego.s_m;
  double v = ego.speed_mps;
  for (int k = 0; k < kHorizonSteps; ++k) {
    const double a = std::clamp((v_ref_mps - v) / kHorizonDt_s, -limits.decel_max_mps2, limits.accel_max_mps2);
    plan[static_cast<std::size_t>(k)] = PlanPoint{k * kHorizonDt_s, s, v, a};
    s += v * kHorizonDt_s;
    v = std::max(0.0, v + a * kHorizonDt_s);
  }
  return plan;
}

double track_plan_accel(const SpeedPlan& plan, double t_s, double speed_mps, double speed_gain_1ps) {
  const double index = std::clamp(t_s / kHorizonDt_s, 0.0, static_cast<double>(kHorizonSteps - 1));
  const auto k = static_cast<std::size_t>(std::floor(index));
  const auto k1 = std::min<std::size_t>(k + 1, kHorizonSteps - 1);
  const double w = index - static_cast<double>(k);
  const double v_ref = (1.0 - w) * plan[k].speed_mps + w * plan[k1].speed_mps;
  return plan[k].accel_mps2 + speed_gain_1ps * (v_ref - speed_mps);
}

}  // namespace vil::planner
