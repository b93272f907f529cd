#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "vil/planner/tracking_mpc.hpp"

namespace vil::planner {

// The route's curvature along s, as the map gives it (map/route): a sample
// every spacing_m from s = 0. Without samples the road is straight.
struct RoadProfile {
  double spacing_m = 1.0;
  std::vector<double> curvature_1pm;
  std::vector<int> lane_count;  // per sample: lanes 0 .. n-1 exist there

  // The fewest lanes anywhere in [from, to]; without a map, no limit.
  int min_lane_count(double from_m, double to_m) const {
    if (lane_count.empty()) return std::numeric_limits<int>::max();
    const auto index = [&](double s) {
      return static_cast<std::size_t>(
          std::clamp(std::floor(s / spacing_m), 0.0, static_cast<double>(lane_count.size() - 1)));
    };
    int fewest = std::numeric_limits<int>::max();
    for (std::size_t i = index(from_m); i <= index(to_m); ++i) fewest = std::min(fewest, lane_count[i]);
    return fewest;
  }

  // Linear between samples, the end samples held beyond the ends.
  double curvature_at(double s_m) const {
    if (curvature_1pm.empty()) return 0.0;
    const double k = std::clamp(s_m / spacing_m, 0.0, static_cast<double>(curvature_1pm.size() - 1));
    const auto i = static_cast<std::size_t>(k);
    if (i + 1 >= curvature_1pm.size()) return curvature_1pm.back();
    const double f = k - static_cast<double>(i);
    return curvature_1pm[i] + f * (curvature_1pm[i + 1] - curvature_1pm[i]);
  }
};

// How fast the ego may take the route's curves (planner.yaml's `curves`).
struct CurveSpeedParams {
  double lateral_accel_max_mps2{};  // v^2 |kappa| in a curve
  double approach_decel_mps2{};     // slowing for a curve ahead at most this hard
  double preview_m{};               // curves this far ahead are seen
};

// The highest speed from which the ego can still slow, at the approach
// deceleration, to each curve's sqrt(a_lat / |kappa|) by the time it
// reaches it, over the preview; infinite where no curve is in it.
inline double curve_speed_cap_mps(const RoadProfile& road, double s_m, const CurveSpeedParams& p) {
  double cap = INFINITY;
  for (double d = 0.0; d <= p.preview_m; d += road.spacing_m) {
    const double k = std::fabs(road.curvature_at(s_m + d));
    if (k * 1e6 < p.lateral_accel_max_mps2) continue;  // a radius beyond 1000 km: straight
    const double v_curve = std::sqrt(p.lateral_accel_max_mps2 / k);
    cap = std::min(cap, std::sqrt(v_curve * v_curve + 2.0 * p.approach_decel_mps2 * d));
  }
  return cap;
}

// The plans' curvatures are relative to the road (their e_psi is the
// heading error to it); the MPC steers the car's own: the road's is added
// at each reference point's station. A straight road adds nothing.
inline void add_road_curvature(TrackingReference& ref, const RoadProfile& road) {
  for (std::size_t i = 0; i < ref.kappa_1pm.size() && i < ref.s_m.size(); ++i) {
    const double k = road.curvature_at(ref.s_m[i]);
    if (k != 0.0) ref.kappa_1pm[i] += k;
  }
}

}  // namespace vil::planner
