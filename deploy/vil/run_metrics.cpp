#include "run_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <tuple>
#include <utility>

namespace vil::front {

namespace {

constexpr double kJoulesPerKwh = 3.6e6;
constexpr double kLaneHoldS = 1.0;  // a lane counts as changed once the ego has been in the new one this long

int count_full_stops(const std::vector<EgoSample>& ego) {
  int stops = 0;
  double slow_since = -1.0;
  bool counted = false;
  for (const auto& e : ego) {
    if (e.speed_mps < kStopSpeedMps) {
      slow_since = slow_since < 0.0 ? e.t_s : slow_since;
      if (!counted && e.t_s - slow_since >= kStopMinS) {
        ++stops;
        counted = true;
      }
    } else {
      slow_since = -1.0;
      counted = false;
    }
  }
  return stops;
}

int count_lane_changes(const std::vector<EgoSample>& ego) {
  if (ego.empty()) {
    return 0;
  }
  int changes = 0, lane = ego.front().lane_index, candidate = lane;
  double candidate_since = 0.0;
  for (const auto& e : ego) {
    if (e.lane_index == lane) {
      candidate = lane;
    } else if (e.lane_index != candidate) {
      candidate = e.lane_index;
      candidate_since = e.t_s;
    } else if (e.t_s - candidate_since >= kLaneHoldS) {
      lane = candidate;
      ++changes;
    }
  }
  return changes;
}

double measured_energy_j(const std::vector<EnergySample>& energy) {
  double j = 0.0;
  for (std::size_t i = 1; i < energy.size(); ++i) {
    const double dt = energy[i].t_s - energy[i - 1].t_s;
    j += dt * (energy[i].fuel_power_w + energy[i].battery_power_w);
  }
  return j;
}

// The ego's sample at (or just before) time t, by binary search.
const EgoSample* ego_at(const std::vector<EgoSample>& ego, double t) {
  auto it = std::upper_bound(ego.begin(), ego.end(), t, [](double v, const EgoSample& e) { return v < e.t_s; });
  return it == ego.begin() ? nullptr : &*std::prev(it);
}

// Bumper-to-bumper gaps in the ego's lane: to anyone, and to vehicles ahead.
std::pair<double, double> min_gaps_m(const MetricsInputs& in) {
  double any = -1.0, ahead = -1.0;
  const auto keep_min = [](double& m, double g) { m = m < 0.0 ? g : std::min(m, g); };
  for (const auto& n : in.neighbours) {
    const auto* e = ego_at(in.ego, n.t_s);
    if (e == nullptr || e->lane_index != n.lane_index) {
      continue;
    }
    const double g = std::fabs(n.s_m - e->s_m) - 0.5 * (n.length_m + in.ego_length_m);
    keep_min(any, g);
    if (n.s_m > e->s_m) {
      keep_min(ahead, g);
    }
  }
  return {any, ahead};
}

}  // namespace

double model_energy_j(const std::vector<TorqueSample>& torque, double c1, double c2) {
  double j = 0.0;
  for (std::size_t i = 1; i < torque.size(); ++i) {
    const auto& s = torque[i];
    j += (s.t_s - torque[i - 1].t_s) * std::max(c1 * s.wheel_torque_nm * s.speed_mps + c2 * s.speed_mps, 0.0);
  }
  return j;
}

RunMetrics compute_run_metrics(const MetricsInputs& in) {
  RunMetrics m;
  if (!in.ego.empty()) {
    m.distance_m = in.ego.back().s_m - in.ego.front().s_m;
    m.travel_time_s = in.ego.back().t_s - in.ego.front().t_s;
  }
  m.full_stops = count_full_stops(in.ego);
  m.lane_changes = count_lane_changes(in.ego);
  m.energy_kwh = measured_energy_j(in.energy) / kJoulesPerKwh;
  m.model_energy_kwh = model_energy_j(in.torque, in.c1, in.c2) / kJoulesPerKwh;
  m.mpge = m.energy_kwh > 0.0 ? (m.distance_m / kMetersPerMile) / (m.energy_kwh / kGallonEquivalentKwh) : 0.0;
  std::tie(m.min_gap_m, m.min_gap_ahead_m) = min_gaps_m(in);
  for (std::size_t i = 0; i < in.failsafe.size(); ++i) {
    m.failsafe_activations += in.failsafe[i] && (i == 0 || !in.failsafe[i - 1]) ? 1 : 0;
  }
  for (const auto& p : in.plans) {
    m.lane_change_failures += p.lane_change_backup ? 1 : 0;
    m.emergency_stop_plans += p.emergency_stop ? 1 : 0;
  }
  return m;
}

}  // namespace vil::front
