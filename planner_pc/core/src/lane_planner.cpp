#include "vil/planner/lane_planner.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace vil::planner {

namespace {

// The truth powertrain starts its engine for drive torque above this speed; below it the car launches on electricity.
constexpr double kEngineDriveSpeedMps = 5.5;
constexpr double kCostTieJ = 1.0;

// The ego where a plan has brought it: at the line of the last light planned (or where it is now).
struct PlanState {
  double s_m = 0.0, t_s = 0.0, v_mps = 0.0;
  int lane = 0;
  bool coasted = false;  // it slowed or stopped: driving again starts the engine
  double energy_j = 0.0;
  int lane_changes = 0;
  int lights_left_of_right = 0;
};

struct Search {
  const LanePlanInput& in;
  const LanePlannerParams& p;
  const PointMassParams& vehicle;
  const EnergyModel& energy;
  int depth = 0;
  std::vector<int> lanes;
  LightApproach first_approach = LightApproach::kPass;
  double first_arrival_s = 0.0;
  LanePlan best;

  double kinetic_j(double from_mps, double to_mps) const {
    return to_mps > from_mps
               ? energy.c1 * vehicle.mass_kg * vehicle.wheel_radius_m * 0.5 * (to_mps * to_mps - from_mps * from_mps)
               : 0.0;
  }
  // Energy to speed up from the state's speed to `to_mps`, with the engine start that takes after a coast.
  double drive_off_j(const PlanState& st, double to_mps) const {
    const bool starts = to_mps > st.v_mps + 0.1 && to_mps > kEngineDriveSpeedMps && st.coasted;
    return kinetic_j(st.v_mps, to_mps) + (starts ? p.engine_restart_j : 0.0);
  }
  // Time and speed at the line driving `d_m` from `v0` toward `v_lane` at the re-acceleration rate.
  std::pair<double, double> free_arrival(double d_m, double v0, double v_lane) const {
    if (v_lane <= v0) return {d_m / std::max(v_lane, 0.1), v_lane};
    const double d_acc = (v_lane * v_lane - v0 * v0) / (2.0 * p.accel_mps2);
    if (d_acc >= d_m) {
      const double v = std::sqrt(v0 * v0 + 2.0 * p.accel_mps2 * d_m);
      return {(v - v0) / p.accel_mps2, v};
    }
    return {(v_lane - v0) / p.accel_mps2 + (d_m - d_acc) / v_lane, v_lane};
  }

  void leaf(const PlanState& st) {
    const bool turns_back = in.previous_target_lane >= 0 && lanes.front() != in.previous_target_lane;
    const double cost = st.energy_j + p.time_weight_j_per_s * st.t_s +
                        p.lane_change_cost_j * (st.lane_changes + (turns_back ? 1 : 0)) +
                        p.keep_right_cost_j * st.lights_left_of_right;
    ++best.sequences;
    if (best.found && cost >= best.cost - kCostTieJ) return;
    best.found = true;
    best.cost = cost;
    best.energy_j = st.energy_j;
    best.time_s = st.t_s;
    best.lane_changes = st.lane_changes;
    best.lanes = lanes;
    best.next_approach = first_approach;
    best.next_arrival_s = first_arrival_s;
  }

  void reach(const PlanState& st, LightApproach how, double t_s, double v_mps, bool coasted, double energy_j, int lane,
             int light) {
    PlanState next = st;
    next.s_m = in.lights[static_cast<std::size_t>(light)].stop_line_s_m;
    next.t_s = t_s;
    next.v_mps = v_mps;
    next.coasted = coasted;
    next.energy_j += energy_j;
    next.lane = lane;
    next.lane_changes += lane != st.lane ? 1 : 0;
    next.lights_left_of_right += lane > 0 ? 1 : 0;
    if (light == 0) {
      first_approach = how;
      first_arrival_s = t_s;
    }
    lanes.push_back(lane);
    expand(next, light + 1);
    lanes.pop_back();
  }

  void approaches(const PlanState& st, int lane, int light) {
    const auto& L = in.lights[static_cast<std::size_t>(light)];
    const auto l = static_cast<std::size_t>(lane);
    const double d = std::max(0.0, L.stop_line_s_m - st.s_m);
    const double v_lane = light == 0 && l < in.lane_speed_mps.size()
                              ? std::min(in.lane_speed_mps[l], in.speed_limit_mps)
                              : in.speed_limit_mps;
    const auto [t_free_s, v_free] = free_arrival(d, st.v_mps, v_lane);
    const double at_free_s = st.t_s + t_free_s;
    const double road_j = energy.c2 * d;  // the c2 v term over the way, whatever the speed profile
    const bool blocked = l < L.blocked_by_lane.size() && L.blocked_by_lane[l];
    const int queued = l < L.queued_by_lane.size() ? L.queued_by_lane[l] : 0;
    const auto& windows = l < L.green_by_lane.size() ? L.green_by_lane[l] : std::vector<GreenWindow>{};
    for (const auto& w : windows) {
      if (blocked) break;
      const double open_s = (w.begin_s > 0.0 ? w.begin_s + p.start_up_lost_time_s : std::max(w.begin_s, 0.0)) +
                            queued * p.saturation_headway_s;
      if (open_s >= w.end_s || w.end_s <= at_free_s) continue;
      if (open_s <= at_free_s) {
        reach(st, LightApproach::kPass, at_free_s, v_free, false, road_j + drive_off_j(st, v_free), lane, light);
        return;
      }
      const double v_roll = d / std::max(open_s - st.t_s, 1e-3);
      if (v_roll >= p.min_rolling_speed_mps) {
        reach(st, LightApproach::kTimed, open_s, v_roll, v_roll < st.v_mps - 1.0, road_j + drive_off_j(st, v_roll),
              lane, light);
      }
      reach(st, LightApproach::kStop, open_s, 0.0, true, road_j + drive_off_j(st, v_free), lane, light);
      return;
    }
    // No green known to be usable: red until the SPaT's knowledge ends, then the expected wait of an unknown light.
    const double wait_s = std::max(0.0, L.known_until_s - at_free_s) + p.unknown_red_probability * p.unknown_red_wait_s;
    const double stop_j = p.unknown_red_probability * (p.engine_restart_j + kinetic_j(0.0, in.speed_limit_mps));
    reach(st, LightApproach::kUnknown, at_free_s + wait_s, v_free, false, road_j + drive_off_j(st, v_free) + stop_j,
          lane, light);
  }

  void expand(const PlanState& st, int light) {
    if (light >= depth) {
      leaf(st);
      return;
    }
    const int lane_count = static_cast<int>(in.lights[static_cast<std::size_t>(light)].green_by_lane.size());
    // The lane it is in first: among plans of equal cost, the one with fewer lane changes wins.
    for (int k = 0; k < lane_count; ++k) {
      const int lane = k == 0 ? st.lane : (k <= st.lane ? k - 1 : k);
      if (lane >= lane_count || std::abs(lane - st.lane) > 1 || (in.keep_lane && lane != st.lane)) continue;
      if (light == 0 && in.next_light_lane >= 0 && lane != in.next_light_lane) continue;
      approaches(st, lane, light);
    }
  }
};

}  // namespace

const char* to_string(LightApproach a) {
  switch (a) {
    case LightApproach::kPass: return "pass";
    case LightApproach::kTimed: return "timed";
    case LightApproach::kStop: return "stop";
    case LightApproach::kUnknown: break;
  }
  return "unknown";
}

LanePlan plan_lanes(const LanePlanInput& in, const LanePlannerParams& params, const PointMassParams& vehicle,
                    const EnergyModel& energy) {
  Search search{in,
                params,
                vehicle,
                energy,
                std::min(params.lights, static_cast<int>(in.lights.size())),
                {},
                LightApproach::kPass,
                0.0,
                {}};
  if (search.depth == 0) return {};
  PlanState start;
  start.s_m = in.ego_s_m;
  start.v_mps = in.ego_speed_mps;
  start.lane = in.current_lane;
  start.coasted = in.ego_speed_mps < kEngineDriveSpeedMps;
  search.expand(start, 0);
  return search.best;
}

}  // namespace vil::planner
