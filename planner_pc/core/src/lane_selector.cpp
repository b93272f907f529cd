#include "vil/planner/lane_selector.hpp"

#include <cmath>
#include <cstdlib>

namespace vil::planner {

namespace {

bool queue_blocked_at_green(const LaneSelectorInput& input, const LaneObservation& lane,
                            const LaneSelectorParams& params) {
  const auto& head = lane.queue_head;
  return params.blocked_queue_rule && lane.phase == LightPhase::kGreen && head && head->s_m > input.ego_s_m &&
         head->speed_mps < params.standstill_speed_mps &&
         lane.stop_line_s_m - head->s_m <= params.blocked_head_distance_m &&
         lane.green_elapsed_s >= params.start_up_lost_time_s + params.saturation_headway_s;
}

bool blocked(const LaneAssessment& a) {
  return a.arrival_case == ArrivalCase::kBlockedQueue || a.arrival_case == ArrivalCase::kBehindLeftTurner;
}

// The paper keeps the lane when none passes, which treats every NONPASS lane
// alike; a blocked lane also misses the next green, so it is left for the
// nearest lane that is not blocked (the least arrival time among equals).
void leave_blocked_lane(const LaneSelectorInput& input, const LaneAssessment* current, LaneDecision& d) {
  if (current == nullptr || !blocked(*current)) return;
  const LaneAssessment* best = nullptr;
  for (const auto& a : d.lanes) {
    if (blocked(a)) continue;
    const int distance = std::abs(a.lane_index - input.current_lane);
    const int best_distance = best != nullptr ? std::abs(best->lane_index - input.current_lane) : 0;
    if (best == nullptr || distance < best_distance ||
        (distance == best_distance && a.arrival_time_s < best->arrival_time_s)) {
      best = &a;
    }
  }
  if (best == nullptr) return;
  d.rule = TargetRule::kNonePassLeaveBlocked;
  d.target_lane = best->lane_index;
  d.lane_change = true;
}
// Under keep right, no lane passing is no reason to stay left of the lane
// to the right: the ego moves back to it unless it is blocked.
void keep_right_when_none_pass(const LaneSelectorInput& input, const LaneSelectorParams& params, LaneDecision& d) {
  if (!params.keep_right || d.lane_change || input.current_lane == 0) return;
  for (const auto& a : d.lanes) {
    if (a.lane_index == input.current_lane - 1 && !blocked(a)) {
      d.rule = TargetRule::kNonePassKeepRight;
      d.target_lane = a.lane_index;
      d.lane_change = true;
    }
  }
}

// Least arrival time, another lane's counted with the change margin (under
// keep right, not a lane to the right: returning there needs no gain). Arrivals
// within the tie tolerance are equal: the rightmost lane wins them under the
// keep-right rule, else the current lane.
bool judged_earlier(const LaneAssessment& a, const LaneAssessment& best, int current_lane,
                    const LaneSelectorParams& params) {
  const auto judged_s = [&](const LaneAssessment& l) {
    const bool margin = l.lane_index > current_lane || (l.lane_index < current_lane && !params.keep_right);
    return l.arrival_time_s + (margin ? params.lane_change_margin_s : 0.0);
  };
  const double difference_s = judged_s(a) - judged_s(best);
  const double tie_s = params.keep_right ? params.arrival_tie_s : 0.0;
  if (difference_s < -tie_s) return true;
  if (difference_s > tie_s) return false;
  return params.keep_right ? a.lane_index < best.lane_index : a.lane_index == current_lane;
}
}  // namespace

double estimate_arrival_time_s(double distance_to_light_m, double ego_speed_mps,
                               const std::optional<FrontVehicle>& front, const LaneSelectorParams& params,
                               ArrivalCase* which) {
  const double v = ego_speed_mps;
  const auto set = [which](ArrivalCase c) {
    if (which != nullptr) {
      *which = c;
    }
  };
  if (v < params.min_ego_speed_mps) {
    // A standing ego has no constant-speed estimate: it starts after the
    // start-up lost time and accelerates at the start-up acceleration.
    set(ArrivalCase::kEgoStanding);
    return params.start_up_lost_time_s +
           std::sqrt(2.0 * std::max(0.0, distance_to_light_m) / params.start_up_accel_mps2);
  }
  const double free_time = distance_to_light_m / v;
  if (!front) {
    set(ArrivalCase::kFreeRoad);
    return free_time;
  }
  const double gap = front->s_m;  // relative to the ego
  const double vf = front->speed_mps;
  if (vf >= v) {
    set(ArrivalCase::kFrontNotSlower);
    return free_time;
  }
  const double t_catch = gap / (v - vf);
  if (v * t_catch >= distance_to_light_m) {
    set(ArrivalCase::kReachesLightFirst);
    return free_time;
  }
  set(ArrivalCase::kCatchesUp);
  // Paper: t_catch + (s_tl (v - v_f) - v (s_f - s)) / ((v - v_f) v_f).
  return t_catch + (distance_to_light_m * (v - vf) - v * gap) / ((v - vf) * vf);
}

// In RED: an arrival after the red that the next green still covers.
bool passes_at_the_next_green(const LaneObservation& lane, double arrival_time_s, const LaneSelectorParams& params,
                              LaneAssessment& a) {
  if (arrival_time_s < lane.remaining_s) {
    return false;
  }
  if (params.next_green_window && lane.next_green_ends_in_s && arrival_time_s >= *lane.next_green_ends_in_s) {
    a.arrival_case = ArrivalCase::kAfterTheNextGreen;
    return false;
  }
  return true;
}

LaneAssessment assess_lane(const LaneSelectorInput& input, const LaneObservation& lane,
                           const LaneSelectorParams& params) {
  LaneAssessment a;
  a.lane_index = lane.lane_index;
  if (params.left_turner_blocks && lane.left_turner && lane.left_turner->s_m > input.ego_s_m &&
      lane.left_turner->s_m < lane.stop_line_s_m) {
    a.arrival_case = ArrivalCase::kBehindLeftTurner;
    a.c_pass = CPass::kNonPass;
    return a;
  }
  if (queue_blocked_at_green(input, lane, params)) {
    // Its head should have started by now: nothing behind it passes this green.
    a.arrival_case = ArrivalCase::kBlockedQueue;
    a.c_pass = CPass::kNonPass;
    return a;
  }
  const double d_light = lane.stop_line_s_m - input.ego_s_m;
  std::optional<FrontVehicle> front;
  if (lane.front && lane.front->s_m - input.ego_s_m < d_light) {
    front = FrontVehicle{lane.front->s_m - input.ego_s_m, lane.front->speed_mps};
  }
  const bool queue = front && front->speed_mps < params.standstill_speed_mps;
  if (queue && input.ego_speed_mps >= params.min_ego_speed_mps) {
    // A standing vehicle makes the constant-speed estimate infinite and the
    // paper's RED rule would then say PASS into the queue. Instead: the queue
    // starts to move (from its tail) after the green onset, the lost time and
    // one saturation headway per queued vehicle; if the ego reaches the tail
    // earlier it has to stop.
    const double queued = std::floor((d_light - front->s_m) / params.jam_spacing_m) + 1.0;
    const double green_in_s = lane.phase == LightPhase::kRed ? lane.remaining_s : 0.0;
    const double tail_moves_s = green_in_s + params.start_up_lost_time_s + queued * params.saturation_headway_s;
    const double reach_tail_s = front->s_m / input.ego_speed_mps;
    a.arrival_case = ArrivalCase::kQueue;
    a.arrival_time_s = std::max(d_light / input.ego_speed_mps, tail_moves_s + front->s_m / input.ego_speed_mps);
    const bool stops = reach_tail_s < tail_moves_s;
    const bool passes_in_green = lane.phase == LightPhase::kGreen ? a.arrival_time_s < lane.remaining_s
                                 : lane.phase == LightPhase::kRed
                                     ? passes_at_the_next_green(lane, a.arrival_time_s, params, a)
                                     : false;
    a.c_pass = !stops && passes_in_green ? CPass::kPass : CPass::kNonPass;
    return a;
  }
  a.arrival_time_s = estimate_arrival_time_s(d_light, input.ego_speed_mps, front, params, &a.arrival_case);
  const bool arrival_known = std::isfinite(a.arrival_time_s);
  switch (lane.phase) {
    case LightPhase::kGreen:
      a.c_pass = arrival_known && lane.remaining_s > a.arrival_time_s ? CPass::kPass : CPass::kNonPass;
      break;
    case LightPhase::kRed:
      // Red ends before the ego arrives: it passes at the next green.
      a.c_pass =
          arrival_known && passes_at_the_next_green(lane, a.arrival_time_s, params, a) ? CPass::kPass : CPass::kNonPass;
      break;
    case LightPhase::kYellow:
    case LightPhase::kUnknown:
      a.c_pass = CPass::kNonPass;  // conservative, as the paper does for YELLOW
      break;
  }
  return a;
}

LaneDecision select_lane(const LaneSelectorInput& input, const LaneSelectorParams& params) {
  LaneDecision d;
  d.target_lane = input.current_lane;
  if (input.lanes.empty()) {
    return d;
  }
  int passing = 0;
  const LaneAssessment* best = nullptr;
  const LaneAssessment* current = nullptr;
  for (const auto& lane : input.lanes) {
    d.lanes.push_back(assess_lane(input, lane, params));
  }
  for (const auto& a : d.lanes) {
    if (a.lane_index == input.current_lane) {
      current = &a;
    }
    if (a.c_pass != CPass::kPass) {
      continue;
    }
    ++passing;
    if (best == nullptr || judged_earlier(a, *best, input.current_lane, params)) {
      best = &a;
    }
  }
  const int lanes = static_cast<int>(d.lanes.size());
  if (passing == 0) {
    d.rule = TargetRule::kNonePassKeep;
    d.c_pass = current != nullptr ? current->c_pass : CPass::kNonPass;
    leave_blocked_lane(input, current, d);
    keep_right_when_none_pass(input, params, d);
    return d;
  }
  // The paper states the cases "only one", "none" and "all"; with three or
  // more lanes and several (not all) passing, the same least-arrival choice
  // is applied among the passing lanes.
  d.rule = passing == 1 ? TargetRule::kOnlyOnePass
                        : (passing == lanes ? TargetRule::kAllPassLeastArrival : TargetRule::kSomePassLeastArrival);
  d.target_lane = best->lane_index;
  d.c_pass = CPass::kPass;
  d.lane_change = d.target_lane != input.current_lane;
  return d;
}

const char* to_string(TargetRule rule) {
  switch (rule) {
    case TargetRule::kOnlyOnePass: return "only one lane PASS: take it";
    case TargetRule::kNonePassKeep: return "no lane PASS: keep the current lane";
    case TargetRule::kNonePassLeaveBlocked: return "no lane PASS: leave the blocked lane for one that is not";
    case TargetRule::kNonePassKeepRight: return "no lane PASS: keep right";
    case TargetRule::kCrawlOnlyPassKeep: return "the change passes only at the timed approach's crawl: keep";
    case TargetRule::kAllPassLeastArrival: return "all lanes PASS: least arrival time";
    case TargetRule::kSomePassLeastArrival: return "several lanes PASS: least arrival time among them";
    case TargetRule::kNoLanes: return "no lanes observed: keep";
    case TargetRule::kSelectorDisabled: return "lane selector off (strategy): keep";
    case TargetRule::kLanePlanner: return "lane planner: least predicted energy and time over the next lights";
    case TargetRule::kNoSignalAhead: return "no signal ahead: keep";
  }
  return "?";
}

const char* to_string(ArrivalCase c) {
  switch (c) {
    case ArrivalCase::kFreeRoad: return "free road";
    case ArrivalCase::kFrontNotSlower: return "front vehicle not slower";
    case ArrivalCase::kReachesLightFirst: return "reaches the light before the front vehicle";
    case ArrivalCase::kCatchesUp: return "catches up the slower front vehicle";
    case ArrivalCase::kQueue: return "standing queue ahead";
    case ArrivalCase::kEgoStanding: return "ego standing";
    case ArrivalCase::kBlockedQueue: return "queue head standing at the stop line in green: blocked";
    case ArrivalCase::kBehindLeftTurner: return "a vehicle ahead signals a left turn: it waits at the line";
    case ArrivalCase::kAfterTheNextGreen: return "arrives after the next green has ended";
  }
  return "?";
}

}  // namespace vil::planner
