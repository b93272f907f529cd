#pragma once

#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "vil/planner/lane_change.hpp"
#include "vil/planner/lane_change_requests.hpp"
#include "vil/planner/lane_keeping.hpp"
#include "vil/planner/lane_planner.hpp"
#include "vil/planner/lane_selector.hpp"
#include "vil/planner/strategy.hpp"
#include "vil/planner/tracking_mpc.hpp"

namespace vil::planner {

// planner.yaml's `road` (or a snapshot's): no value here.
struct RoadGeometry {
  int lane_count{};
  double lane_width_m{};
  double speed_limit_mps{};
};

constexpr double kEgoLengthM = 4.6;  // Hyundai Ioniq: 4470 mm, rounded up

struct EgoObservation {
  double s_m = 0.0, speed_mps = 0.0, e_y_m = 0.0, e_psi_rad = 0.0;  // e_y from the current lane's centre
  int lane_index = 0;
  double torque_nm = 0.0;  // current wheel-torque request, u_k
  double curvature_1pm = 0.0;
};

enum class TurnSignal { kNone, kLeft, kRight, kHazard };

struct ObservedVehicle {
  int lane_index = 0;
  double s_m = 0.0, lateral_offset_m = 0.0, speed_mps = 0.0, length_m = 4.6, width_m = 1.8;
  double accel_mps2 = 0.0;
  TurnSignal turn_signal = TurnSignal::kNone;
};

struct PhaseInterval {
  LightPhase phase = LightPhase::kUnknown;
  double duration_s = 0.0;
};

struct ObservedSignal {
  double stop_line_s_m = 0.0;
  std::vector<int> lane_indices;
  LightPhase phase = LightPhase::kUnknown;  // kUnknown also when the SPaT is unavailable
  double remaining_s = 0.0;
  // Time since the green began, where the source knows it (a snapshot); the
  // planner core otherwise tracks the green onset itself.
  std::optional<double> green_elapsed_s;
  // The colour intervals after the current one, as the SPaT predicts them.
  std::vector<PhaseInterval> next_phases;
};

struct PlannerInputs {
  double time_s = 0.0;
  EgoObservation ego;
  std::vector<ObservedVehicle> vehicles;
  std::vector<ObservedSignal> signals;
  // The curves ahead allow at most this speed now (curve_speed_cap_mps); the plans keep below it.
  double curve_speed_cap_mps = INFINITY;
  // The lanes the road has all along the next lane change's way (map/route);
  // no lane change starts toward a lane at or beyond it.
  int lanes_ahead = std::numeric_limits<int>::max();
};

// kEmergencyStop: lane keeping found no feasible plan (e.g. a vehicle cut in
// closer than the gap constraint allows); the plan brakes to a stop at the
// emergency deceleration, so the tracking MPC is never left without a plan.
enum class PlannerUsed { kLaneKeeping, kLaneChange, kLaneKeepingBackup, kEmergencyStop, kNone };

struct PlanPoint2 {
  double t_s, s_m, e_y_m, heading_rad, curvature_1pm, speed_mps, accel_mps2;
};

// The car's place in the lane a minimal-risk stop should keep it in: the
// lane its centre will be in `lookahead_s` on along its present heading
// (an adjacent one only if the road has it).
struct StopLanePlace {
  int lane_index = 0;
  double offset_m = 0.0, heading_rad = 0.0;
};
StopLanePlace stop_lane_place(const EgoObservation& ego, const RoadGeometry& road, double lookahead_s);

struct PlannerOutput {
  LaneDecision decision;
  PlannerUsed planner = PlannerUsed::kNone;
  int target_lane = 0;
  std::string solver_status;
  int solver_iterations = 0;
  bool lane_change_failed = false;
  // The lane-change request that ended in this cycle, and how (kNone: none ended).
  LaneChangeOutcome lane_change_outcome = LaneChangeOutcome::kNone;
  bool lane_change_committed = false;  // ... and a lane change of it had started
  std::vector<PlanPoint2> trajectory;  // 50 points, t from the plan's start
};

// The lane change: when one may start, how it is planned, when it is
// followed on or abandoned.
// The fields planner.yaml's `lane_change` sets have no value here.
struct LaneChangeParams {
  double vehicle_range_m = 80.0;
  // The lane change avoids this many nearest ahead and behind per lane (and
  // the free space's bounds); 0: every vehicle within vehicle_range_m.
  int vehicles_per_lane_side{};
  double d_min_m{};
  double done_tol_m = 0.3;
  // No new lane change below this speed, nor one whose plan slows below it
  // before the car is wholly in the target lane: squeezing into a crawling
  // queue is where cut-ins and merges of the surrounding traffic leave no
  // margin, and a car left straddling the lanes at a crawl is hit from behind.
  double min_speed_mps{};
  // A new lane change whose target lane has no gap within the lane change's
  // horizon slows or speeds up toward one it can be beside within this time
  // (reach_gap), and starts once the gap is within the horizon; 0: it fails
  // at once, as the paper's.
  double gap_approach_lookahead_s{};
  // Heading bound of the lane-change OCP. The paper's pi/2 lets a slow lane
  // change swing the car 25 degrees across the lane; a bound near what a
  // driver uses keeps the manoeuvre recoverable if it is abandoned.
  double heading_max_rad{};
  // No lane change starts that the vehicle behind in the target lane could
  // only follow by braking harder than the rule allows.
  RearGapRule rear_gap;
  // A lane change whose re-plan fails is followed on along its last plan once
  // the ego's body would be over the line this much later on its present heading.
  double commit_lookahead_s{};
  // A lane change starts once this many consecutive plans ask for the same
  // target lane (1: at the first, as the paper). The queue estimates behind
  // C_pass can flip from one plan to the next.
  int confirm_plans{};
  // A lane change the selector calls off while the ego is still in its own
  // lane, within abandon_within_m of its centre, is abandoned for lane
  // keeping, which steers back to the centre; false: every lane change is
  // followed to its end, as the paper. Further out, swerving back in front
  // of the target lane's traffic is the greater risk.
  bool abandon_called_off{};
  double abandon_within_m = 0.5;
};

// What planner.yaml sets (read_planner_config) has its one default there and
// no value here; the rest are the model's constants.
struct PlannerCoreParams {
  Strategy strategy{};
  RoadGeometry road;
  LaneSelectorParams selector;
  LaneKeepingWeights lane_keeping;
  double t_gap_s{};
  double d_safe_m{};
  double follow_range_m = 150.0;
  double approach_decel_mps2 = 1.5;  // to a slower vehicle's following gap, and to a NONPASS stop line
  double queue_restart_gap_m{};      // FlowSpeedParams::restart_gap_m
  // Energy-aware strategies time their approach to a red stop line or to
  // their slot behind the queue there (held_point, timed_approach_reference).
  // Off: the paper's flow speed.
  bool timed_approach{};
  TimedApproachParams timed;
  LanePlannerParams lane_planner;
  LaneChangeParams lane_change;
  double emergency_decel_mps2 = 4.0;
  PointMassParams vehicle;
  EnergyModel energy;
  NlpSettings nlp;
};

// The speed a vehicle behind the ego is predicted to accelerate up to in a
// lane change: its leader's (it follows it), at least its own, at most the
// speed limit. The ego leads it when it is nearer than any vehicle ahead of
// it in its lane.
double rear_vehicle_speed_cap_mps(const PlannerInputs& in, const ObservedVehicle& rear, double speed_limit_mps);

// The planner PC's logic without any middleware: lane selector -> lane change
// (once per manoeuvre, followed until done) or lane keeping (receding horizon,
// warm-started), with lane keeping as the backup when a lane change fails.
class PlannerCore {
 public:
  explicit PlannerCore(const PlannerCoreParams& params);
  PlannerOutput plan(const PlannerInputs& in);
  bool lane_change_active() const { return active_lc_.has_value(); }
  const PlannerCoreParams& params() const { return params_; }

 private:
  std::optional<ObservedSignal> next_signal(const PlannerInputs& in) const;
  LanePlanInput lane_plan_input(const PlannerInputs& in) const;
  LaneDecision lane_planner_decision(const PlannerInputs& in, const LaneSelectorInput& sel,
                                     const ObservedSignal& signal);
  LaneSelectorInput selector_input(const PlannerInputs& in, const ObservedSignal& signal) const;
  FlowSpeedParams flow_speed_params() const;
  // Energy-aware lane keeping that times its arrival at a held point.
  bool timed() const;
  std::vector<double> own_lane_flow_speed_mps(const PlannerInputs& in,
                                              const std::optional<FrontVehiclePrediction>& front) const;
  bool change_passes_only_at_the_crawl(const PlannerInputs& in, LaneSelectorInput sel, const LaneDecision& d) const;
  std::optional<HeldPoint> held_point(const PlannerInputs& in, const ObservedSignal& signal) const;
  LaneKeepingProblem lane_keeping_problem(const PlannerInputs& in, const LaneDecision& d,
                                          const std::optional<ObservedSignal>& signal,
                                          const std::vector<double>& cap_mps) const;
  LaneChangeProblem lane_change_problem(const PlannerInputs& in, int target_lane, const LaneDecision& decision,
                                        const std::optional<ObservedSignal>& signal) const;
  // Solves a lane change toward `target_lane` and fills `out`; false if there is no free space or no solution.
  PlannerOutput plan_cycle(const PlannerInputs& in, std::vector<LaneChangeAttempt>& attempts);
  // A new lane change with no gap in its horizon may approach one: then
  // `approach_reference_mps` is the speed reference that does.
  LaneChangeAttempt plan_lane_change(const PlannerInputs& in, int target_lane, const LaneDecision& decision,
                                     const std::optional<ObservedSignal>& signal, PlannerOutput& out,
                                     std::vector<double>* approach_reference_mps = nullptr);
  std::optional<GapApproach> approach_gap(const LaneChangeProblem& problem,
                                          const std::optional<ObservedSignal>& signal) const;
  void watch_green_onset(const PlannerInputs& in, const std::optional<ObservedSignal>& signal);
  double green_elapsed_s(const PlannerInputs& in, const ObservedSignal& signal) const;
  void fill_emergency_stop(const PlannerInputs& in, PlannerOutput& out) const;
  void fill_from_lane_keeping(const LaneKeepingSolution& sol, PlannerOutput& out) const;
  void fill_from_lane_change(const LaneChangeSolution& sol, PlannerOutput& out) const;

  PlannerCoreParams params_;
  LaneKeepingPlanner lane_keeping_;
  struct ActiveLaneChange {
    LaneChangeSolution solution;
    int from_lane;
    int target_lane;
    double start_time_s;
    int solved_in_lane;  // the ego's lane when `solution` was solved: its e_y is from that lane's centre
    double solved_time_s;
  };
  // The ego's body is over the line into the target lane: a failed re-plan
  // must not steer it back across in front of the from-lane's traffic.
  bool past_the_line(const PlannerInputs& in, const ActiveLaneChange& lc) const;
  // The last lane-change plan from now on (its e_y from the ego's present
  // lane), or false once its horizon has run out.
  bool hold_lane_change(const PlannerInputs& in, const ActiveLaneChange& lc, PlannerOutput& out) const;
  std::optional<ActiveLaneChange> active_lc_;
  bool lane_change_confirmed(const LaneDecision& d);
  struct LaneChangeRequest {
    int target_lane = -1;
    int plans = 0;  // consecutive plans that asked for it
  };
  LaneChangeRequest lc_request_;
  LaneChangeRequests lc_requests_;
  struct GreenWatch {
    double stop_line_s_m;
    bool green;
    double green_since_s;
  };
  std::optional<GreenWatch> green_watch_;  // the next light's phase as last seen, and its green onset
  double last_lane_keeping_s_ = 0.0;
  // This cycle's arrival at the next line as the lane planner timed it, for the lane keeping.
  std::optional<HeldPoint> planned_arrival_;
  int previous_planned_lane_ = -1;
};

// Samples a 50-point plan (t from its start) for the tracking MPC starting
// `elapsed_s` into it.
TrackingReference sample_for_mpc(const std::vector<PlanPoint2>& plan, double elapsed_s, const TrackingMpcParams& p);

const char* to_string(PlannerUsed p);

}  // namespace vil::planner
