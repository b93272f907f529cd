#include "vil/planner/planner_core.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace vil::planner {

namespace {

constexpr int N = kHorizonSteps;
constexpr double kDt = kHorizonDt_s;
constexpr double kGapApproachSpeedMarginMps = 2.0;

bool uses_lane_planner(Strategy s) {
  return s == Strategy::kLanePlanner || s == Strategy::kLanePlannerLanes || s == Strategy::kLanePlannerSpeed;
}
// Changes lanes: the lane selector's strategies and the lane planner's with lanes.
bool uses_selector(Strategy s) {
  return s == Strategy::kProposed || s == Strategy::kSelectorOnly || s == Strategy::kLanePlanner ||
         s == Strategy::kLanePlannerLanes;
}
bool uses_energy(Strategy s) {
  return s == Strategy::kProposed || s == Strategy::kEnergyOnly || s == Strategy::kEnergyOnlyTimed ||
         s == Strategy::kLanePlanner || s == Strategy::kLanePlannerSpeed;
}
bool always_timed(Strategy s) {
  return s == Strategy::kEnergyOnlyTimed || s == Strategy::kLanePlanner || s == Strategy::kLanePlannerSpeed;
}

void cap(std::vector<double>& speeds_mps, double cap_mps) {
  for (auto& v : speeds_mps) {
    v = std::min(v, cap_mps);
  }
}

bool controls_lane(const ObservedSignal& s, int lane) {
  return s.lane_indices.empty() ||
         std::find(s.lane_indices.begin(), s.lane_indices.end(), lane) != s.lane_indices.end();
}

// A vehicle's s as gaps use it: d_safe is centre to centre for two cars of
// the ego's length, so a longer vehicle (bus, truck) has its reference moved
// back by its extra half-length.
double gap_reference_s_m(const ObservedVehicle& v) {
  return v.s_m - 0.5 * std::max(0.0, v.length_m - kEgoLengthM);
}

std::optional<FrontVehicle> nearest_ahead(const PlannerInputs& in, int lane) {
  std::optional<FrontVehicle> best;
  for (const auto& v : in.vehicles) {
    const double s = gap_reference_s_m(v);
    if (v.lane_index == lane && v.s_m > in.ego.s_m && (!best || s < best->s_m)) {
      best = FrontVehicle{s, v.speed_mps};
    }
  }
  return best;
}

// Between the ego and the stop line in `lane`: the vehicle nearest the line
// (the queue head) and the nearest one showing its left indicator.
struct BeforeTheLine {
  std::optional<FrontVehicle> queue_head;
  std::optional<FrontVehicle> left_turner;
};
BeforeTheLine before_the_line(const PlannerInputs& in, int lane, double stop_line_s_m) {
  BeforeTheLine out;
  for (const auto& v : in.vehicles) {
    if (v.lane_index != lane || v.s_m <= in.ego.s_m || v.s_m >= stop_line_s_m) continue;
    if (!out.queue_head || v.s_m > out.queue_head->s_m) out.queue_head = FrontVehicle{v.s_m, v.speed_mps};
    if (v.turn_signal == TurnSignal::kLeft && (!out.left_turner || v.s_m < out.left_turner->s_m)) {
      out.left_turner = FrontVehicle{v.s_m, v.speed_mps};
    }
  }
  return out;
}

// The least speed of a lane-change plan while the car is not yet wholly in the
// target lane (its centre farther than `in_target_m` from the lane's centre).
double straddling_min_speed_mps(const LaneChangeSolution& sol, double y_target_m, double in_target_m) {
  double least = sol.v_mps.empty() ? 0.0 : sol.v_mps.front();
  for (std::size_t i = 0; i < sol.v_mps.size() && i < sol.e_y_m.size(); ++i) {
    if (std::fabs(sol.e_y_m[i] - y_target_m) <= in_target_m) break;
    least = std::min(least, sol.v_mps[i]);
  }
  return least;
}

// The queue forming in the ego's lane before the stop line: the standing
// vehicle farthest back, and how many moving ones are behind it (all of
// them, with none standing).
struct QueueAhead {
  std::optional<double> standing_tail_s_m;
  int moving_behind_tail = 0;
};

std::optional<FrontVehiclePrediction> own_lane_front(const PlannerInputs& in) {
  if (const auto f = nearest_ahead(in, in.ego.lane_index)) return FrontVehiclePrediction{f->s_m, f->speed_mps};
  return std::nullopt;
}

void keep_lane(LaneDecision& d, int lane, TargetRule rule) {
  d.rule = rule;
  d.target_lane = lane;
  d.lane_change = false;
  for (const auto& a : d.lanes) {
    if (a.lane_index == lane) d.c_pass = a.c_pass;
  }
}

QueueAhead queue_before_the_line(const PlannerInputs& in, double stop_line_s_m, const LaneSelectorParams& q) {
  const auto before_line = [&](const ObservedVehicle& v) {
    return v.lane_index == in.ego.lane_index && v.s_m > in.ego.s_m && gap_reference_s_m(v) < stop_line_s_m;
  };
  QueueAhead queue;
  for (const auto& v : in.vehicles) {
    if (before_line(v) && v.speed_mps < q.standstill_speed_mps &&
        (!queue.standing_tail_s_m || gap_reference_s_m(v) < *queue.standing_tail_s_m)) {
      queue.standing_tail_s_m = gap_reference_s_m(v);
    }
  }
  for (const auto& v : in.vehicles) {
    if (before_line(v) && v.speed_mps >= q.standstill_speed_mps &&
        (!queue.standing_tail_s_m || gap_reference_s_m(v) < *queue.standing_tail_s_m)) {
      ++queue.moving_behind_tail;
    }
  }
  return queue;
}

}  // namespace

const char* to_string(PlannerUsed p) {
  switch (p) {
    case PlannerUsed::kLaneKeeping: return "lane_keeping";
    case PlannerUsed::kLaneChange: return "lane_change";
    case PlannerUsed::kLaneKeepingBackup: return "lane_keeping_backup";
    case PlannerUsed::kEmergencyStop: return "emergency_stop";
    case PlannerUsed::kNone: return "none";
  }
  return "?";
}

double rear_vehicle_speed_cap_mps(const PlannerInputs& in, const ObservedVehicle& rear, double speed_limit_mps) {
  std::optional<double> leader_s_m, leader_speed_mps;
  if (in.ego.lane_index == rear.lane_index) {
    leader_s_m = in.ego.s_m;
    leader_speed_mps = in.ego.speed_mps;
  }
  for (const auto& v : in.vehicles) {
    if (v.lane_index == rear.lane_index && v.s_m > rear.s_m && (!leader_s_m || v.s_m < *leader_s_m)) {
      leader_s_m = v.s_m;
      leader_speed_mps = v.speed_mps;
    }
  }
  return std::min(speed_limit_mps, std::max(rear.speed_mps, leader_speed_mps.value_or(speed_limit_mps)));
}

StopLanePlace stop_lane_place(const EgoObservation& ego, const RoadGeometry& road, double lookahead_s) {
  const double w = road.lane_width_m;
  const double ahead_m = ego.e_y_m + ego.speed_mps * std::sin(ego.e_psi_rad) * lookahead_s;
  const int step = ahead_m > 0.5 * w ? 1 : ahead_m < -0.5 * w ? -1 : 0;
  const int lane = std::clamp(ego.lane_index + step, 0, road.lane_count - 1);
  return {lane, ego.e_y_m + (ego.lane_index - lane) * w, ego.e_psi_rad};
}

PlannerCore::PlannerCore(const PlannerCoreParams& params) : params_(params), lane_keeping_(params.nlp) {}

std::optional<ObservedSignal> PlannerCore::next_signal(const PlannerInputs& in) const {
  std::optional<ObservedSignal> best;
  for (const auto& s : in.signals) {
    if (s.stop_line_s_m > in.ego.s_m && (!best || s.stop_line_s_m < best->stop_line_s_m)) {
      best = s;
    }
  }
  return best;
}

LaneSelectorInput PlannerCore::selector_input(const PlannerInputs& in, const ObservedSignal& signal) const {
  LaneSelectorInput sel;
  sel.ego_s_m = in.ego.s_m;
  sel.ego_speed_mps = in.ego.speed_mps;
  sel.current_lane = in.ego.lane_index;
  for (int lane = 0; lane < params_.road.lane_count; ++lane) {
    LaneObservation obs;
    obs.lane_index = lane;
    obs.stop_line_s_m = signal.stop_line_s_m;
    obs.phase = controls_lane(signal, lane) ? signal.phase : LightPhase::kUnknown;
    obs.remaining_s = signal.remaining_s;
    obs.front = nearest_ahead(in, lane);
    const auto ahead = before_the_line(in, lane, signal.stop_line_s_m);
    obs.queue_head = ahead.queue_head;
    obs.left_turner = ahead.left_turner;
    obs.green_elapsed_s = obs.phase == LightPhase::kGreen ? green_elapsed_s(in, signal) : 0.0;
    if (obs.phase == LightPhase::kRed && !signal.next_phases.empty() &&
        signal.next_phases.front().phase == LightPhase::kGreen) {
      obs.next_green_ends_in_s = signal.remaining_s + signal.next_phases.front().duration_s;
    }
    sel.lanes.push_back(obs);
  }
  return sel;
}

// While the timed approach may be slowing the ego on purpose, a lane change
// is kept only if the lanes judged at its own lane's flow speed (the speed it
// would drive without the slow-down) ask for it too. Judged at the crawl, a
// free lane beside a queue at red arrives after the red ends and "passes",
// and the selector would leave a lane the timed approach passes without a
// stop. The lanes' assessments stay those at the ego's speed.
bool PlannerCore::change_passes_only_at_the_crawl(const PlannerInputs& in, LaneSelectorInput sel,
                                                  const LaneDecision& d) const {
  if (!timed() || !d.lane_change || in.ego.speed_mps < params_.selector.min_ego_speed_mps) {
    return false;
  }
  const auto flow = own_lane_flow_speed_mps(in, own_lane_front(in));
  sel.ego_speed_mps = std::max(in.ego.speed_mps, flow.empty() ? 0.0 : flow.front());
  return select_lane(sel, params_.selector).target_lane != d.target_lane;
}

std::vector<double> PlannerCore::own_lane_flow_speed_mps(const PlannerInputs& in,
                                                         const std::optional<FrontVehiclePrediction>& front) const {
  return flow_speed_reference(params_.road.speed_limit_mps, front, in.ego.s_m, in.ego.speed_mps, flow_speed_params());
}

FlowSpeedParams PlannerCore::flow_speed_params() const {
  FlowSpeedParams flow;
  flow.follow_range_m = params_.follow_range_m;
  flow.approach_decel_mps2 = params_.approach_decel_mps2;
  flow.d_safe_m = params_.d_safe_m;
  flow.t_gap_s = params_.t_gap_s;
  flow.standstill_mps = params_.selector.standstill_speed_mps;
  flow.restart_gap_m = params_.queue_restart_gap_m;
  return flow;
}

// Where the ego's lane holds it before the next light, and until when: the
// slot behind the queue that the vehicles ahead form at the stop line (a
// standing tail, and every moving vehicle behind it joining it), until the
// green's start wave reaches that slot; with no vehicle ahead, the stop line
// until the green. None in yellow, nor in green once the queue ahead moves.
std::optional<HeldPoint> PlannerCore::held_point(const PlannerInputs& in, const ObservedSignal& signal) const {
  const bool red = signal.phase == LightPhase::kRed;
  if (!red && signal.phase != LightPhase::kGreen) {
    return std::nullopt;
  }
  const double green_in_s = red ? signal.remaining_s : -green_elapsed_s(in, signal);
  const auto queue = queue_before_the_line(in, signal.stop_line_s_m, params_.selector);
  if (!queue.standing_tail_s_m && (!red || queue.moving_behind_tail == 0)) {
    return red ? std::optional<HeldPoint>(HeldPoint{signal.stop_line_s_m - in.ego.s_m, green_in_s}) : std::nullopt;
  }
  const double last_s_m = queue.standing_tail_s_m
                              ? *queue.standing_tail_s_m - queue.moving_behind_tail * params_.selector.jam_spacing_m
                              : signal.stop_line_s_m - (queue.moving_behind_tail - 1) * params_.selector.jam_spacing_m;
  const double clears_in_s = green_in_s + params_.timed.start_wave_s_per_m * (signal.stop_line_s_m - last_s_m) +
                             params_.timed.restart_margin_s;
  return HeldPoint{last_s_m - params_.d_safe_m - in.ego.s_m, clears_in_s};
}

bool PlannerCore::timed() const {
  return uses_energy(params_.strategy) && (params_.timed_approach || always_timed(params_.strategy));
}

namespace {

// The colour intervals of a signal from now, as green windows, and how far they reach.
void green_windows(const ObservedSignal& s, std::vector<GreenWindow>& windows, double& known_until_s) {
  if (s.phase == LightPhase::kUnknown) return;
  double t = 0.0;
  const auto add = [&](LightPhase phase, double duration_s) {
    if (phase == LightPhase::kGreen) windows.push_back({t, t + duration_s});
    t += duration_s;
  };
  add(s.phase, s.remaining_s);
  for (const auto& n : s.next_phases) add(n.phase, n.duration_s);
  known_until_s = std::max(known_until_s, t);
}

// A vehicle standing farther from the line than the queue of those before
// it would reach: it stands for something else (a bus at its stop, a
// breakdown), and its lane does not move past it.
bool stands_away_from_a_queue(const PlannerInputs& in, const ObservedVehicle& v, double stop_line_s_m,
                              const LaneSelectorParams& q) {
  if (v.speed_mps >= q.standstill_speed_mps) return false;
  int before_it = 0;
  for (const auto& o : in.vehicles) {
    before_it += o.lane_index == v.lane_index && o.s_m > v.s_m && o.s_m < stop_line_s_m;
  }
  return stop_line_s_m - v.s_m > (before_it + 1) * q.jam_spacing_m + 0.5 * v.length_m + 5.0;
}

}  // namespace

LanePlanInput PlannerCore::lane_plan_input(const PlannerInputs& in) const {
  const int lanes = params_.road.lane_count;
  LanePlanInput out;
  out.ego_s_m = in.ego.s_m;
  out.ego_speed_mps = in.ego.speed_mps;
  out.current_lane = in.ego.lane_index;
  out.speed_limit_mps = params_.road.speed_limit_mps;
  std::vector<const ObservedSignal*> ahead;
  for (const auto& s : in.signals) {
    if (s.stop_line_s_m > in.ego.s_m) ahead.push_back(&s);
  }
  std::sort(ahead.begin(), ahead.end(),
            [](const ObservedSignal* a, const ObservedSignal* b) { return a->stop_line_s_m < b->stop_line_s_m; });
  double previous_line_s_m = in.ego.s_m;
  for (std::size_t i = 0; i < ahead.size(); ++i) {
    const double line_s_m = ahead[i]->stop_line_s_m;
    if (!out.lights.empty() && line_s_m - out.lights.back().stop_line_s_m < 1.0) continue;  // grouped below
    PlannedLight light;
    light.stop_line_s_m = line_s_m;
    light.green_by_lane.resize(static_cast<std::size_t>(lanes));
    light.queued_by_lane.assign(static_cast<std::size_t>(lanes), 0);
    light.blocked_by_lane.assign(static_cast<std::size_t>(lanes), false);
    for (std::size_t k = i; k < ahead.size() && ahead[k]->stop_line_s_m - line_s_m < 1.0; ++k) {
      for (int lane = 0; lane < lanes; ++lane) {
        if (!controls_lane(*ahead[k], lane)) continue;
        green_windows(*ahead[k], light.green_by_lane[static_cast<std::size_t>(lane)], light.known_until_s);
      }
    }
    for (const auto& v : in.vehicles) {
      if (v.lane_index < 0 || v.lane_index >= lanes || v.s_m <= previous_line_s_m || v.s_m >= line_s_m) continue;
      const auto l = static_cast<std::size_t>(v.lane_index);
      light.queued_by_lane[l] += v.speed_mps < params_.lane_planner.queue_speed_mps ? 1 : 0;
      const bool turner = params_.lane_planner.left_turners_block && v.turn_signal == TurnSignal::kLeft;
      if (turner || stands_away_from_a_queue(in, v, line_s_m, params_.selector)) light.blocked_by_lane[l] = true;
    }
    out.lights.push_back(std::move(light));
    previous_line_s_m = line_s_m;
  }
  for (int lane = 0; lane < lanes; ++lane) {
    double speed_mps = params_.road.speed_limit_mps;
    if (const auto f = nearest_ahead(in, lane);
        f && f->s_m - in.ego.s_m < params_.follow_range_m && f->speed_mps >= params_.selector.standstill_speed_mps) {
      speed_mps = std::min(speed_mps, f->speed_mps);
    }
    out.lane_speed_mps.push_back(speed_mps);
  }
  return out;
}

LaneDecision PlannerCore::lane_planner_decision(const PlannerInputs& in, const LaneSelectorInput& sel,
                                                const ObservedSignal& signal) {
  auto input = lane_plan_input(in);
  input.keep_lane = params_.strategy == Strategy::kLanePlannerSpeed;
  input.previous_target_lane = previous_planned_lane_;
  if (active_lc_) {
    input.next_light_lane = active_lc_->target_lane;
  } else if (in.ego.speed_mps < params_.lane_change.min_speed_mps) {
    input.next_light_lane = in.ego.lane_index;
  }
  const auto plan = plan_lanes(input, params_.lane_planner, params_.vehicle, params_.energy);
  LaneDecision d;
  for (const auto& lane : sel.lanes) d.lanes.push_back(assess_lane(sel, lane, params_.selector));
  keep_lane(d, plan.found ? plan.lanes.front() : in.ego.lane_index, TargetRule::kLanePlanner);
  previous_planned_lane_ = d.target_lane;
  d.lane_change = d.target_lane != in.ego.lane_index;
  const bool waits = plan.next_approach == LightApproach::kTimed || plan.next_approach == LightApproach::kStop;
  if (params_.lane_planner.times_arrival && plan.found && waits && !d.lane_change) {
    planned_arrival_ = HeldPoint{signal.stop_line_s_m - in.ego.s_m, plan.next_arrival_s};
  }
  return d;
}

LaneKeepingProblem PlannerCore::lane_keeping_problem(const PlannerInputs& in, const LaneDecision& d,
                                                     const std::optional<ObservedSignal>& signal,
                                                     const std::vector<double>& cap_mps) const {
  LaneKeepingProblem p;
  p.s0_m = in.ego.s_m;
  p.v0_mps = in.ego.speed_mps;
  p.torque0_nm = in.ego.torque_nm;
  p.v_max_mps = std::min(params_.road.speed_limit_mps, in.curve_speed_cap_mps);
  p.d_safe_m = params_.d_safe_m;
  p.t_gap_s = params_.t_gap_s;
  p.energy_term = uses_energy(params_.strategy);
  p.weights = params_.lane_keeping;
  p.vehicle = params_.vehicle;
  p.energy = params_.energy;
  p.front = own_lane_front(in);
  // The flow speed follows real traffic; a stop line is approached at the
  // speed from which a comfortable stop (approach_decel_mps2) still ends at
  // it, and held there by the virtual vehicle's gap constraint.
  p.v_ref_mps = own_lane_flow_speed_mps(in, p.front);
  for (std::size_t i = 0; i < p.v_ref_mps.size() && i < cap_mps.size(); ++i) {
    p.v_ref_mps[i] = std::min(p.v_ref_mps[i], cap_mps[i]);
  }
  if (signal && timed()) {
    for (const auto& held : {held_point(in, *signal), planned_arrival_}) {
      if (!held) continue;
      if (const auto slow_down = timed_approach_reference(p.v_max_mps, p.v0_mps, *held, params_.timed)) {
        for (std::size_t i = 0; i < p.v_ref_mps.size(); ++i) {
          p.v_ref_mps[i] = std::min(p.v_ref_mps[i], (*slow_down)[i]);
        }
      }
    }
  }
  // NONPASS: hold at the stop line with a standing virtual vehicle, unless the
  // ego can no longer stop comfortably before it (then it clears the junction).
  if (signal && d.c_pass == CPass::kNonPass) {
    const double distance = signal->stop_line_s_m - in.ego.s_m;
    const double comfortable_stop_m = in.ego.speed_mps * in.ego.speed_mps / (2.0 * 3.0);
    const bool can_stop = distance > comfortable_stop_m || signal->phase == LightPhase::kRed;
    const auto virtual_front = stop_line_as_front_vehicle(signal->stop_line_s_m, params_.d_safe_m);
    if (can_stop && (!p.front || virtual_front.s_m - params_.d_safe_m < p.front->s_m)) {
      p.front = virtual_front;
      cap(p.v_ref_mps, std::sqrt(2.0 * params_.approach_decel_mps2 * std::max(0.0, distance - 2.0)));
    }
  }
  return p;
}

std::optional<GapApproach> PlannerCore::approach_gap(const LaneChangeProblem& problem,
                                                     const std::optional<ObservedSignal>& signal) const {
  if (params_.lane_change.gap_approach_lookahead_s <= N * kDt) return std::nullopt;
  GapApproachLimits limits;
  limits.lookahead_s = params_.lane_change.gap_approach_lookahead_s;
  // Above the lane change's own minimum: the OBCA plan that follows the approach slows further to fit the gap.
  limits.min_speed_mps = params_.lane_change.min_speed_mps + kGapApproachSpeedMarginMps;
  // The lane change must end before the light's stop line, held at d_safe as a standing vehicle there would be.
  if (signal && signal->stop_line_s_m > problem.s0_m) limits.last_s_m = signal->stop_line_s_m - params_.d_safe_m;
  return reach_gap(problem, 0.5 * params_.road.lane_width_m, limits);
}

LaneChangeAttempt PlannerCore::plan_lane_change(const PlannerInputs& in, int target_lane, const LaneDecision& decision,
                                                const std::optional<ObservedSignal>& signal, PlannerOutput& out,
                                                std::vector<double>* approach_reference_mps) {
  if (!active_lc_ && target_lane >= in.lanes_ahead) {
    out.solver_status = "rejected: the road has " + std::to_string(in.lanes_ahead) +
                        " lane(s) along the change, no lane " + std::to_string(target_lane);
    return LaneChangeAttempt::kSafetyRejected;
  }
  auto problem = lane_change_problem(in, target_lane, decision, signal);
  const auto fs = select_free_space(problem, 0.5 * params_.road.lane_width_m, kEgoLengthM);
  const auto approach = [&](const char* why) {
    const auto gap = approach_reference_mps ? approach_gap(problem, signal) : std::nullopt;
    if (!gap) return false;
    *approach_reference_mps = gap_approach_reference(problem, *gap);
    char text[96];
    std::snprintf(text, sizeof text, "; approaching a gap in lane %d: beside it in %.1f s at s = %.1f m", target_lane,
                  gap->beside_in_s, gap->beside_s_m);
    out.solver_status = std::string(why) + text;
    return true;
  };
  if (!fs) {
    if (approach("no free space within the horizon")) return LaneChangeAttempt::kApproachingGap;
    out.solver_status = "no free space in the target lane";
    return LaneChangeAttempt::kNoFreeSpace;
  }
  if (!active_lc_) {
    if (const auto gap_m = rear_gap_short_m(problem, *fs, params_.lane_change.rear_gap)) {
      char why[160];
      std::snprintf(why, sizeof why, "the vehicle behind in lane %d is %.1f m back, nearer than it could brake for",
                    target_lane, *gap_m);
      if (approach(why)) return LaneChangeAttempt::kApproachingGap;
      out.solver_status = std::string("rejected: ") + why;
      return LaneChangeAttempt::kSafetyRejected;
    }
  }
  problem.free_space = *fs;
  if (params_.lane_change.vehicles_per_lane_side > 0) {
    keep_nearest_obstacles(problem, params_.road.lane_width_m, params_.lane_change.vehicles_per_lane_side);
  }
  auto sol = solve_lane_change(problem, params_.nlp);
  out.solver_status = sol.nlp.solver_status;
  out.solver_iterations = sol.nlp.iterations;
  if (!sol.ok()) {
    return LaneChangeAttempt::kSolverFailed;
  }
  if (!active_lc_ &&
      straddling_min_speed_mps(sol, problem.y_target_m, 0.5 * (params_.road.lane_width_m - problem.ego_width_m)) <
          params_.lane_change.min_speed_mps) {
    if (approach("the plan into it slows below lane_change.min_speed_mps between the lanes")) {
      return LaneChangeAttempt::kApproachingGap;
    }
    out.solver_status += "; rejected: slows below lane_change.min_speed_mps between the lanes";
    return LaneChangeAttempt::kSafetyRejected;
  }
  out.planner = PlannerUsed::kLaneChange;
  out.target_lane = target_lane;
  fill_from_lane_change(sol, out);
  const int from = active_lc_ ? active_lc_->from_lane : in.ego.lane_index;
  const double started = active_lc_ ? active_lc_->start_time_s : in.time_s;
  active_lc_ = ActiveLaneChange{std::move(sol), from, target_lane, started, in.ego.lane_index, in.time_s};
  return LaneChangeAttempt::kPlanned;
}

bool PlannerCore::past_the_line(const PlannerInputs& in, const ActiveLaneChange& lc) const {
  const double w = params_.road.lane_width_m;
  const double heading_drift_m = in.ego.speed_mps * std::sin(in.ego.e_psi_rad) * params_.lane_change.commit_lookahead_s;
  const double from_centre_m = (in.ego.lane_index - lc.from_lane) * w + in.ego.e_y_m + heading_drift_m;
  const double toward_target_m = lc.target_lane > lc.from_lane ? from_centre_m : -from_centre_m;
  return toward_target_m > 0.5 * (w - LaneChangeProblem{}.ego_width_m);
}

bool PlannerCore::hold_lane_change(const PlannerInputs& in, const ActiveLaneChange& lc, PlannerOutput& out) const {
  const auto first = static_cast<int>(std::lround((in.time_s - lc.solved_time_s) / kDt));
  if (first >= N) return false;
  const auto& sol = lc.solution;
  const double shift_m = (lc.solved_in_lane - in.ego.lane_index) * params_.road.lane_width_m;
  out.trajectory.clear();
  for (int i = 0; i < N; ++i) {
    const int k = std::min(first + i, N);
    const auto u = static_cast<std::size_t>(k);
    const double beyond_s = (first + i - k) * kDt;  // past the plan's end: on at its last speed, straight
    const bool planned = k < N;
    out.trajectory.push_back({i * kDt, sol.s_m[u] + beyond_s * sol.v_mps[u], sol.e_y_m[u] + shift_m,
                              planned ? sol.e_psi_rad[u] : 0.0, planned ? sol.kappa_1pm[u] : 0.0, sol.v_mps[u],
                              planned ? (sol.v_mps[u + 1] - sol.v_mps[u]) / kDt : 0.0});
  }
  out.planner = PlannerUsed::kLaneChange;
  out.target_lane = lc.target_lane;
  out.solver_status += "; over the line: the last plan into the target lane is followed";
  return true;
}

LaneChangeProblem PlannerCore::lane_change_problem(const PlannerInputs& in, int target_lane,
                                                   const LaneDecision& decision,
                                                   const std::optional<ObservedSignal>& signal) const {
  const double w = params_.road.lane_width_m;
  const int current = in.ego.lane_index;
  LaneChangeProblem p;
  p.s0_m = in.ego.s_m;
  p.v0_mps = in.ego.speed_mps;
  p.e_y0_m = in.ego.e_y_m;
  p.e_psi0_rad = in.ego.e_psi_rad;
  p.torque0_nm = in.ego.torque_nm;
  p.kappa0_1pm = in.ego.curvature_1pm;
  p.y_target_m = (target_lane - current) * w;
  // The ego's centre stays within the lanes it changes between: once across,
  // within the target lane (a swerve around a car braking ahead there would
  // cross back in front of the traffic it has just left).
  const int lo = std::min(current, target_lane), hi = std::max(current, target_lane);
  p.e_y_min_m = std::min((lo - current - 0.5) * w, in.ego.e_y_m - 0.05);
  p.e_y_max_m = std::max((hi - current + 0.5) * w, in.ego.e_y_m + 0.05);
  p.v_max_mps = std::min(params_.road.speed_limit_mps, in.curve_speed_cap_mps);
  p.e_psi_bound_rad = std::max(params_.lane_change.heading_max_rad, std::fabs(in.ego.e_psi_rad) + 0.01);
  p.d_min_m = params_.lane_change.d_min_m;
  p.vehicle = params_.vehicle;
  // Every lane's vehicles: the lane the ego leaves stays beside it until the change ends.
  for (const auto& v : in.vehicles) {
    if (std::fabs(v.s_m - in.ego.s_m) <= params_.lane_change.vehicle_range_m) {
      // A vehicle behind is predicted at no less than its present speed, and
      // one accelerating goes on up to its leader's speed: that it brakes now
      // is no licence to merge in front of it (it may stop braking).
      const bool behind = v.s_m < in.ego.s_m;
      const double accel_mps2 = behind ? std::max(0.0, v.accel_mps2) : v.accel_mps2;
      const double cap_mps = behind ? rear_vehicle_speed_cap_mps(in, v, params_.road.speed_limit_mps) : 0.0;
      p.vehicles.push_back({v.s_m, (v.lane_index - current) * w + v.lateral_offset_m, v.speed_mps, v.length_m,
                            v.width_m, accel_mps2, cap_mps});
    }
  }
  // A light the ego may not pass in a lane stands in that lane as an obstacle at the stop line.
  if (signal && signal->stop_line_s_m > in.ego.s_m) {
    for (const auto& a : decision.lanes) {
      const bool involved = a.lane_index == current || a.lane_index == target_lane;
      if (involved && a.c_pass == CPass::kNonPass) {
        p.vehicles.push_back({signal->stop_line_s_m + 0.5, (a.lane_index - current) * w, 0.0, 1.0, 0.5 * w});
      }
    }
  }
  return p;
}

void PlannerCore::fill_from_lane_keeping(const LaneKeepingSolution& sol, PlannerOutput& out) const {
  out.trajectory.clear();
  for (int i = 0; i < N; ++i) {
    const auto u = static_cast<std::size_t>(i);
    out.trajectory.push_back(
        {i * kDt, sol.s_m[u], 0.0, 0.0, 0.0, sol.v_mps[u], (sol.v_mps[u + 1] - sol.v_mps[u]) / kDt});
  }
}

void PlannerCore::fill_from_lane_change(const LaneChangeSolution& sol, PlannerOutput& out) const {
  out.trajectory.clear();
  for (int i = 0; i < N; ++i) {
    const auto u = static_cast<std::size_t>(i);
    out.trajectory.push_back({i * kDt, sol.s_m[u], sol.e_y_m[u], sol.e_psi_rad[u], sol.kappa_1pm[u], sol.v_mps[u],
                              (sol.v_mps[u + 1] - sol.v_mps[u]) / kDt});
  }
}

void PlannerCore::watch_green_onset(const PlannerInputs& in, const std::optional<ObservedSignal>& signal) {
  if (!signal) {
    green_watch_.reset();
    return;
  }
  const bool green = signal->phase == LightPhase::kGreen;
  if (!green_watch_ || green_watch_->stop_line_s_m != signal->stop_line_s_m) {
    // A green already showing when the light comes into view is taken to
    // start now: the blocked-queue rule then waits its full delay.
    green_watch_ = GreenWatch{signal->stop_line_s_m, green, in.time_s};
    return;
  }
  if (green && !green_watch_->green) {
    green_watch_->green_since_s = in.time_s;
  }
  green_watch_->green = green;
}

double PlannerCore::green_elapsed_s(const PlannerInputs& in, const ObservedSignal& signal) const {
  if (signal.green_elapsed_s) {
    return *signal.green_elapsed_s;
  }
  const bool watched = green_watch_ && green_watch_->stop_line_s_m == signal.stop_line_s_m && green_watch_->green;
  return watched ? in.time_s - green_watch_->green_since_s : 0.0;
}

PlannerOutput PlannerCore::plan(const PlannerInputs& in) {
  std::vector<LaneChangeAttempt> attempts;
  auto out = plan_cycle(in, attempts);
  if (attempts.empty()) attempts.push_back(LaneChangeAttempt::kNone);
  for (const auto a : attempts) {
    const auto ended = lc_requests_.step(out.decision.lane_change, out.decision.target_lane, a);
    if (ended != LaneChangeOutcome::kNone) {
      out.lane_change_outcome = ended;
      out.lane_change_committed = lc_requests_.last_ended_committed();
    }
  }
  return out;
}

PlannerOutput PlannerCore::plan_cycle(const PlannerInputs& in, std::vector<LaneChangeAttempt>& attempts) {
  PlannerOutput out;
  const auto signal = next_signal(in);
  watch_green_onset(in, signal);
  planned_arrival_.reset();
  if (!signal) {
    out.decision.rule = TargetRule::kNoSignalAhead;
    out.decision.target_lane = in.ego.lane_index;
    out.decision.c_pass = CPass::kPass;
  } else {
    const auto sel = selector_input(in, *signal);
    if (uses_lane_planner(params_.strategy)) {
      out.decision = lane_planner_decision(in, sel, *signal);
    } else if (uses_selector(params_.strategy)) {
      out.decision = select_lane(sel, params_.selector);
      if (change_passes_only_at_the_crawl(in, sel, out.decision)) {
        keep_lane(out.decision, in.ego.lane_index, TargetRule::kCrawlOnlyPassKeep);
      }
    } else {
      out.decision.target_lane = in.ego.lane_index;
      out.decision.rule = TargetRule::kSelectorDisabled;
      out.decision.lanes.push_back(
          assess_lane(sel, sel.lanes[static_cast<std::size_t>(in.ego.lane_index)], params_.selector));
      out.decision.c_pass = out.decision.lanes.back().c_pass;
    }
  }
  out.target_lane = out.decision.target_lane;
  const bool confirmed = lane_change_confirmed(out.decision);

  if (active_lc_) {
    const bool arrived =
        in.ego.lane_index == active_lc_->target_lane && std::fabs(in.ego.e_y_m) < params_.lane_change.done_tol_m;
    const bool overdue = in.time_s - active_lc_->start_time_s >= 2.0 * N * kDt;
    const bool called_off = params_.lane_change.abandon_called_off && in.ego.lane_index == active_lc_->from_lane &&
                            std::fabs(in.ego.e_y_m) < params_.lane_change.abandon_within_m &&
                            out.decision.target_lane == active_lc_->from_lane;
    if (!arrived && !overdue && !called_off) {
      // Re-planned every cycle from the present state and traffic: a stored
      // plan replayed open-loop does not see a queue that came into range.
      attempts.push_back(plan_lane_change(in, active_lc_->target_lane, out.decision, signal, out));
      if (attempts.back() == LaneChangeAttempt::kPlanned) {
        return out;
      }
      if (past_the_line(in, *active_lc_) && hold_lane_change(in, *active_lc_, out)) {
        attempts.back() = LaneChangeAttempt::kHeld;
        return out;
      }
      out.lane_change_failed = true;
    } else {
      attempts.push_back(arrived   ? LaneChangeAttempt::kArrived
                         : overdue ? LaneChangeAttempt::kSafetyRejected
                                   : LaneChangeAttempt::kAbandoned);
    }
    active_lc_.reset();
  }

  const bool deferred =
      out.decision.lane_change && (in.ego.speed_mps < params_.lane_change.min_speed_mps || !confirmed);
  if (out.decision.lane_change && in.ego.speed_mps < params_.lane_change.min_speed_mps) {
    attempts.push_back(LaneChangeAttempt::kSafetyRejected);
  }
  std::vector<double> approach_reference_mps;
  bool approaching = false;
  if (!out.lane_change_failed && !deferred && uses_selector(params_.strategy) && out.decision.lane_change) {
    const int step = out.decision.target_lane > in.ego.lane_index ? 1 : -1;
    attempts.push_back(
        plan_lane_change(in, in.ego.lane_index + step, out.decision, signal, out, &approach_reference_mps));
    if (attempts.back() == LaneChangeAttempt::kPlanned) {
      return out;
    }
    approaching = attempts.back() == LaneChangeAttempt::kApproachingGap;
    out.lane_change_failed = !approaching;
  }
  // Lane keeping: the normal planner, the approach to a gap, and the backup of a failed lane change.
  LaneDecision keep = out.decision;
  if (out.lane_change_failed || deferred || approaching || !uses_selector(params_.strategy)) {
    keep.c_pass = out.decision.lanes.empty() ? out.decision.c_pass : CPass::kNonPass;
    for (const auto& a : out.decision.lanes) {
      if (a.lane_index == in.ego.lane_index) keep.c_pass = a.c_pass;
    }
  }
  const auto problem = lane_keeping_problem(in, keep, signal, approach_reference_mps);
  const int elapsed_steps = std::clamp(static_cast<int>(std::lround((in.time_s - last_lane_keeping_s_) / kDt)), 0, N);
  last_lane_keeping_s_ = in.time_s;
  const auto sol = lane_keeping_.solve(problem, elapsed_steps);
  out.planner = out.lane_change_failed ? PlannerUsed::kLaneKeepingBackup : PlannerUsed::kLaneKeeping;
  out.target_lane = in.ego.lane_index;
  if (approaching) {
    out.solver_status += "; " + sol.nlp.solver_status;
  } else if (!out.lane_change_failed) {
    out.solver_status = sol.nlp.solver_status;
  } else {
    out.solver_status += "; backup: " + sol.nlp.solver_status;
  }
  out.solver_iterations = sol.nlp.iterations;
  if (sol.ok()) {
    fill_from_lane_keeping(sol, out);
  } else {
    out.planner = PlannerUsed::kEmergencyStop;
    fill_emergency_stop(in, out);
  }
  return out;
}

bool PlannerCore::lane_change_confirmed(const LaneDecision& d) {
  if (!d.lane_change) {
    lc_request_ = {};
    return false;
  }
  if (lc_request_.target_lane != d.target_lane) {
    lc_request_ = {d.target_lane, 0};
  }
  ++lc_request_.plans;
  return lc_request_.plans >= params_.lane_change.confirm_plans;
}

void PlannerCore::fill_emergency_stop(const PlannerInputs& in, PlannerOutput& out) const {
  out.trajectory.clear();
  double s = in.ego.s_m, v = in.ego.speed_mps;
  for (int i = 0; i < N; ++i) {
    const double a = v > 0.0 ? -params_.emergency_decel_mps2 : 0.0;
    out.trajectory.push_back({i * kDt, s, in.ego.e_y_m, 0.0, 0.0, v, a});  // straight on where it is
    s += v * kDt;
    v = std::max(0.0, v + a * kDt);
  }
}

TrackingReference sample_for_mpc(const std::vector<PlanPoint2>& plan, double elapsed_s, const TrackingMpcParams& p) {
  TrackingReference r;
  if (plan.empty()) {
    return r;
  }
  for (int k = 0; k <= p.horizon; ++k) {
    const double t = elapsed_s + k * p.dt_s;
    const double idx = std::clamp(t / kDt, 0.0, static_cast<double>(plan.size() - 1));
    const auto i0 = static_cast<std::size_t>(std::floor(idx));
    const auto i1 = std::min(i0 + 1, plan.size() - 1);
    const double w = idx - static_cast<double>(i0);
    const auto lerp = [&](double a, double b) { return (1.0 - w) * a + w * b; };
    const double beyond = std::max(0.0, t - plan.back().t_s);
    r.s_m.push_back(lerp(plan[i0].s_m, plan[i1].s_m) + beyond * plan.back().speed_mps);
    r.v_mps.push_back(lerp(plan[i0].speed_mps, plan[i1].speed_mps));
    r.a_mps2.push_back(plan[i0].accel_mps2);
    r.kappa_1pm.push_back(plan[i0].curvature_1pm);
  }
  return r;
}

}  // namespace vil::planner
