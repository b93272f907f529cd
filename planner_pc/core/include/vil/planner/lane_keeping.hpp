#pragma once

#include <optional>
#include <string>
#include <vector>

#include "vil/planner/horizon.hpp"
#include "vil/planner/nlp.hpp"
#include "vil/planner/vehicle_params.hpp"

namespace vil::planner {

// The lane-keeping OCP of the paper (eq. 5-10): states s, v; input T_whl;
// forward Euler at 0.1 s over N = 50 steps; cost = energy + smoothness +
// tracking of the flow speed; 0 <= v <= v_max, T_brake <= T <= T_motor and
// the front-vehicle gap constraint with a constant-speed front vehicle.
//
// The clipped energy max(l_e, 0) is written exactly and smoothly with an
// epigraph slack per stage: e_i >= 0, e_i >= c1 T_i v_i + c2 v_i, minimise
// sum e_i. Derivatives are hand-derived: the cost is quadratic in v and
// linear in e, the only nonlinear constraint is the bilinear epigraph, so
// exact Hessians are a handful of constant entries (AutoDiff would add cost
// and nothing in accuracy).
// planner.yaml's `lane_keeping`: no value here.
struct LaneKeepingWeights {
  double energy_per_kj{};  // weight on each kJ of clipped energy
  double smooth{};         // first and second differences of v
  double track{};          // (v - v_ref)^2
};

struct FrontVehiclePrediction {
  double s_m = 0.0;  // at the start of the horizon
  double speed_mps = 0.0;
};

struct LaneKeepingProblem {
  double s0_m = 0.0;
  double v0_mps = 0.0;
  double torque0_nm = 0.0;  // u_{0|k} = u_k: the input already being applied
  bool fix_first_input = true;
  double v_max_mps = 13.9;
  std::vector<double> v_ref_mps;  // N values; empty = v_max
  std::optional<FrontVehiclePrediction> front;
  double d_safe_m = 10.0;  // paper
  double t_gap_s = 1.5;
  bool energy_term = true;  // false: the paper's baseline
  LaneKeepingWeights weights;
  PointMassParams vehicle;
  EnergyModel energy;
};

struct LaneKeepingSolution {
  NlpResult nlp;
  std::vector<double> s_m;        // N + 1
  std::vector<double> v_mps;      // N + 1
  std::vector<double> torque_nm;  // N
  bool ok() const { return nlp.ok(); }
};

// Upper speed bound at step i: v_max, relaxed (when the ego starts above it,
// e.g. after the legal speed drops, or the fixed first input takes it over)
// to what full braking can reach, so the problem stays feasible.
double speed_upper_bound(const LaneKeepingProblem& p, int i);
// The front-gap constraint's bound on s_i + t_gap v_i (needs p.front): the
// gap the paper's constraint asks for, relaxed to what full braking from the
// initial state reaches when the ego cannot do better (a cut-in, a queue that
// stopped closer than d_safe), so the problem stays feasible and the plan brakes.
double gap_bound(const LaneKeepingProblem& p, int i);
// The fixed first input: the applied torque, limited so the model does not roll backwards at standstill.
double first_torque(const LaneKeepingProblem& p);

// A NONPASS red light as a standing virtual front vehicle placed so that the
// gap constraint holds the ego at the stop line: s_front - d_safe = stop line.
FrontVehiclePrediction stop_line_as_front_vehicle(double stop_line_s_m, double d_safe_m);

// How the flow speed follows a slower vehicle ahead.
struct FlowSpeedParams {
  double follow_range_m = 150.0;     // a slower vehicle farther ahead is not followed
  double approach_decel_mps2 = 1.5;  // comfortable: reaches the front's speed at the following gap
  double d_safe_m = 10.0;
  double t_gap_s = 1.5;  // following gap: d_safe + t_gap v_front
  double standstill_mps = 0.5;
  // A standing ego behind a standing vehicle stays until the gap has grown
  // this far beyond the following gap: it does not creep up a queue that closes up.
  double restart_gap_m = 5.0;
};

// Flow-speed reference (paper eq. 8): the legal speed, or, behind a slower
// vehicle within the follow range, the speed from which a comfortable
// deceleration reaches the front vehicle's speed at the following gap, rolled
// out over the horizon against the front's constant-speed prediction. Far
// back it is the legal speed; at the following gap, the front's speed.
std::vector<double> flow_speed_reference(double v_legal_mps, const std::optional<FrontVehiclePrediction>& front,
                                         double ego_s_m, double ego_speed_mps, const FlowSpeedParams& params);

// Timed approach (the eco-approach of SPaT-aware driving): where the ego's
// way is held until a known time (the slot behind the queue at a red light
// until the green's start wave reaches it, or a red stop line until the
// green), the reference that slows from the ego's speed so as to reach the
// held point as it clears, arriving rolling instead of stopping to wait.
struct HeldPoint {
  double distance_m = 0.0;   // from the ego to where it would stand
  double clears_in_s = 0.0;  // until the way ahead of that point starts to move
};
// planner.yaml's `timed`: no value here.
struct TimedApproachParams {
  // An approach that would arrive slower than this ends in a stop anyway:
  // none is made, and the flow speed stops the ego as before.
  double min_arrival_speed_mps{};
  // The slow-down's rate: c2 / (c1 m r_eff), the steepest the paper's clipped
  // energy stage cost prices above zero (with planner.yaml's energy model and
  // PointMassParams). A gentler one is planned as a coast and a late
  // slow-down, and re-planned as the coast again.
  double decel_mps2{};
  // When a queued vehicle starts after the green, per metre from the stop
  // line, and how long after that its slot is clear to roll into.
  double start_wave_s_per_m{};
  double restart_margin_s{};
};
// The reference: a slow-down at decel_mps2 from the ego's speed to the crawl
// speed that, then held, covers d in T (from below it, that speed). nullopt
// when no approach is needed (the legal speed arrives no sooner) or none
// arrives rolling.
std::optional<std::vector<double>> timed_approach_reference(double v_legal_mps, double ego_speed_mps,
                                                            const HeldPoint& held, const TimedApproachParams& params);

class LaneKeepingPlanner {
 public:
  explicit LaneKeepingPlanner(NlpSettings settings = {}) : settings_(settings) {}
  // Warm-starts from the previous solution shifted by `elapsed_steps` when there is one.
  LaneKeepingSolution solve(const LaneKeepingProblem& problem, int elapsed_steps);
  LaneKeepingSolution solve_cold(const LaneKeepingProblem& problem);
  void reset() { previous_.reset(); }

 private:
  NlpSettings settings_;
  std::optional<LaneKeepingSolution> previous_;
};

// Independent check of a plan against the problem, written apart from the
// NLP: dynamics, bounds and gap. Returns a description of each violation.
std::vector<std::string> check_lane_keeping_plan(const LaneKeepingProblem& problem, const LaneKeepingSolution& plan,
                                                 double tolerance);

// True clipped energy of a plan, J (sum of max(l_e, 0) dt).
double plan_energy_j(const EnergyModel& energy, const std::vector<double>& v_mps, const std::vector<double>& torque_nm);

}  // namespace vil::planner
