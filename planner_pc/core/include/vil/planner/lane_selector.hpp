#pragma once

#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace vil::planner {

// Lane selector of the paper (Sec. III): per lane, C_pass in {PASS, NONPASS}
// for the next traffic light, then the target lane.
enum class CPass { kNonPass, kPass };
enum class LightPhase { kRed, kYellow, kGreen, kUnknown };

struct FrontVehicle {
  double s_m = 0.0;
  double speed_mps = 0.0;
};

struct LaneObservation {
  int lane_index = 0;
  LightPhase phase = LightPhase::kUnknown;
  double remaining_s = 0.0;           // T_tl: time left in the current phase
  double stop_line_s_m = 0.0;         // s of the stop line along the route
  std::optional<FrontVehicle> front;  // nearest vehicle ahead in this lane, before the stop line
  // The vehicle nearest the stop line (ahead of the ego, before the line):
  // the head of this lane's queue.
  std::optional<FrontVehicle> queue_head;
  // The nearest vehicle ahead, before the line, that signals a left turn.
  std::optional<FrontVehicle> left_turner;
  double green_elapsed_s = 0.0;  // how long the light has shown GREEN (0 when not green or not known)
  // In RED: when the GREEN that follows ends, from now, where the SPaT gives its length.
  std::optional<double> next_green_ends_in_s;
};

struct LaneSelectorInput {
  double ego_s_m = 0.0;
  double ego_speed_mps = 0.0;
  int current_lane = 0;
  std::vector<LaneObservation> lanes;
};

struct LaneSelectorParams {
  // A front vehicle slower than this is standing: the head or tail of a queue.
  double standstill_speed_mps = 0.5;
  // Queue discharge after the green onset (Greenshields-style saturation flow):
  // the first vehicle moves after the start-up lost time, each next one a
  // saturation headway later; a queued vehicle occupies jam_spacing_m.
  double start_up_lost_time_s = 2.0;
  double saturation_headway_s = 2.0;
  double jam_spacing_m = 7.5;
  // Below this ego speed the constant-speed arrival estimate is undefined; a
  // standing ego arrives after the lost time, accelerating at start_up_accel.
  double min_ego_speed_mps = 0.5;
  double start_up_accel_mps2 = 1.5;
  // The rules below and lane_change_margin_s are planner.yaml's (`selector`);
  // they have no value here, and zero is the paper's selector: every rule off,
  // no margin. The shared-lane rules: with them on, ten seeds had one
  // collision and less MPGe (docs/measurements.md, "Shared through/left lane").
  // A queue head standing within this of the stop line once the green is
  // older than the lost time and one headway waits for another movement (a
  // left turn in a shared lane, a blocked exit): the lane does not discharge.
  bool blocked_queue_rule{};
  double blocked_head_distance_m = 12.0;
  // A vehicle ahead signalling a left turn waits at the line for its own
  // phase or a gap in oncoming traffic (right-hand traffic): the through
  // queue behind it does not discharge with the through green.
  bool left_turner_blocks{};
  // Among several passing lanes, another lane is chosen only if it arrives
  // this much earlier than the current one (0: the paper's least arrival).
  // Estimates a second apart flip between plans and change lanes back and forth.
  double lane_change_margin_s{};
  // Keep right except to pass, as traffic law asks (lane 0 is the
  // rightmost): among passing lanes that arrive equally soon (within
  // arrival_tie_s), the rightmost; a passing lane to the right needs no
  // lane_change_margin_s; and when no lane passes, the lane to the right
  // unless it is blocked. Off: ties and no lane passing keep the current
  // lane (the paper's keep; it leaves ties open).
  bool keep_right{};
  double arrival_tie_s = 0.25;
  // In RED the paper passes "at the next GREEN" whenever the red ends before
  // the ego arrives. With this rule the ego must also arrive before that green
  // ends, where the SPaT says when: an arrival after it meets the next red.
  bool next_green_window{};
};

enum class ArrivalCase {
  kFreeRoad,
  kFrontNotSlower,
  kReachesLightFirst,
  kCatchesUp,
  kQueue,
  kEgoStanding,
  kBlockedQueue,
  kBehindLeftTurner,
  kAfterTheNextGreen  // next_green_window: it arrives in RED once more
};

struct LaneAssessment {
  int lane_index = 0;
  CPass c_pass = CPass::kNonPass;
  double arrival_time_s = std::numeric_limits<double>::infinity();
  ArrivalCase arrival_case = ArrivalCase::kFreeRoad;
};

enum class TargetRule {
  kOnlyOnePass,
  kNonePassKeep,
  kNonePassLeaveBlocked,
  kNonePassKeepRight,
  kCrawlOnlyPassKeep,  // set by the planner core: the change passes only at the timed approach's crawl
  kAllPassLeastArrival,
  kSomePassLeastArrival,
  kNoLanes,
  kSelectorDisabled,
  kLanePlanner,  // the lane planner's least-cost plan (lane_planner.hpp)
  kNoSignalAhead
};

struct LaneDecision {
  int target_lane = 0;
  bool lane_change = false;
  CPass c_pass = CPass::kNonPass;  // for the target lane
  TargetRule rule = TargetRule::kNoLanes;
  std::vector<LaneAssessment> lanes;
};

// Estimated time for the ego to reach the stop line (paper, Sec. III-A-2):
// constant ego speed; a slower front vehicle is caught up and then followed at
// its speed. `distance_to_light_m` is the paper's s_tl taken relative to the
// ego (its catch-up formula reads so). A standing ego uses a start-up model.
double estimate_arrival_time_s(double distance_to_light_m, double ego_speed_mps,
                               const std::optional<FrontVehicle>& front_relative, const LaneSelectorParams& params,
                               ArrivalCase* which);

LaneAssessment assess_lane(const LaneSelectorInput& input, const LaneObservation& lane,
                           const LaneSelectorParams& params);

LaneDecision select_lane(const LaneSelectorInput& input, const LaneSelectorParams& params);

const char* to_string(TargetRule rule);
const char* to_string(ArrivalCase c);

}  // namespace vil::planner
