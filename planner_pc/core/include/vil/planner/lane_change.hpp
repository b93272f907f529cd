#pragma once

#include <optional>
#include <string>
#include <vector>

#include "vil/planner/horizon.hpp"
#include "vil/planner/nlp.hpp"
#include "vil/planner/vehicle_params.hpp"

namespace vil::planner {

// The lane-change OCP of the paper (eq. 11-18): nonlinear point-mass model
// x = [s, v, e_y, e_psi], u = [T_whl, kappa], forward Euler at 0.1 s, N = 50;
// smoothness of v and kappa plus a terminal cost to the target lane; bounds on
// v, T, e_y (road), e_psi, kappa and v^2 kappa; OBCA collision avoidance of the
// ego point against each surrounding vehicle's enlarged rectangle with one dual
// vector per vehicle and step; the terminal set, including s_N inside the
// selected free space. All coordinates are route (Frenet) coordinates with
// e_y measured from the centre of the ego's current lane.
struct SurroundingVehicleState {
  double s_m = 0.0;
  double e_y_m = 0.0;  // lateral position of its centre, same frame as the ego's e_y
  double speed_mps = 0.0;
  double length_m = 4.6;
  double width_m = 1.8;
  double accel_mps2 = 0.0;
  // Above its speed: an accelerating vehicle keeps its acceleration up to this
  // speed. 0: it is predicted at constant speed.
  double speed_cap_mps = 0.0;
};

// Where a surrounding vehicle is predicted t_s from now: at constant speed,
// as the paper predicts, except that a braking vehicle keeps its deceleration
// until it stands (a car braking for a queue does not drive on at its speed),
// and an accelerating one with a speed cap keeps accelerating up to it.
double predicted_s_m(const SurroundingVehicleState& v, double t_s);

struct LaneChangeWeights {
  double smooth_v = 1.0;
  double smooth_kappa1 = 1e3;  // rho_kappa1
  double smooth_kappa2 = 1e3;  // rho_kappa2
  double terminal_y = 10.0;    // rho_y
  double terminal_psi = 10.0;  // rho_psi
};

struct FreeSpace {
  double s_min_m = -1e9;
  double s_max_m = 1e9;
  int rear_vehicle = -1;  // index into vehicles, -1: none
  int front_vehicle = -1;
};

struct LaneChangeProblem {
  double s0_m = 0.0, v0_mps = 0.0, e_y0_m = 0.0, e_psi0_rad = 0.0;
  double torque0_nm = 0.0, kappa0_1pm = 0.0;  // u_{0|k} = u_k
  double y_target_m = 3.5;
  double e_y_min_m = -1.75, e_y_max_m = 5.25;  // road bounds
  double v_max_mps = 13.9;
  double kappa_road_1pm = 0.0;
  double e_psi_bound_rad = 1.5707963267948966;  // paper: pi/2
  double kappa_bound_1pm = 0.1;                 // paper
  double lateral_accel_bound_mps2 = 3.0;        // paper
  double d_min_m = 1.0;                         // OBCA safety distance
  // The ego is a point in the OBCA constraints, so each vehicle's rectangle
  // is grown by the ego's half-extents (their Minkowski sum, exact at zero
  // relative heading) and by a margin, longer along the road: with d_min the
  // ego keeps 3 m bumper to bumper (SUMO registers a collision below its
  // 2.5 m minGap) and 1 m side to side (neighbours in adjacent lanes leave
  // 1.7 m, a truck 1.35 m).
  double ego_length_m = 4.6, ego_width_m = 1.8;
  double enlarge_long_m = 2.0;
  double enlarge_lat_m = 0.0;
  double terminal_y_tol_m = 0.1, terminal_psi_tol_rad = 0.1;  // paper
  // Comfort limits that bound where the ego can be at the end of the horizon (free-space selection).
  double gap_accel_max_mps2 = 2.0, gap_decel_max_mps2 = 3.0;
  std::vector<SurroundingVehicleState> vehicles;  // constant-speed prediction
  FreeSpace free_space;
  LaneChangeWeights weights;
  PointMassParams vehicle;
};

struct LaneChangeSolution {
  NlpResult nlp;
  std::vector<double> s_m, v_mps, e_y_m, e_psi_rad;  // N + 1
  std::vector<double> torque_nm, kappa_1pm;          // N
  int obca_pairs = 0;                                // (vehicle, step) pairs the ego can reach, each with its own duals
  bool ok() const { return nlp.ok(); }
};

// Free-space selection (a documented heuristic in place of the paper's
// ref. [spaceselection]): among the gaps between consecutive target-lane
// vehicles predicted at the end of the horizon, keep those long enough for
// the ego plus margins and reachable within the comfort acceleration limits,
// and choose the one whose admissible interval lies closest to where the ego
// would be at constant speed; ties go to the gap behind (slowing down is
// preferred to speeding up). A gap that takes overtaking a target-lane
// vehicle ahead of the ego, or dropping back behind one behind it, is kept
// only if the ego's own lane leaves it room to do so within the comfort
// limits for as long as the move across takes. Empty if no gap fits: the
// target lane is blocked.
std::optional<FreeSpace> select_free_space(const LaneChangeProblem& p, double target_lane_half_width_m,
                                           double ego_length_m);

// The vehicle that will follow the ego once it is in the target lane may be
// caught up with only as UN Regulation 157 (ALKS, lane change, 5.2.6.5)
// allows: reacting after reaction_s and braking at no more than decel_mps2,
// it keeps at least the distance the ego covers in time_gap_s.
// planner.yaml's `lane_change.rear_gap`: no value here.
struct RearGapRule {
  double reaction_s{};
  double decel_mps2{};
  double time_gap_s{};
};
// Bumper to bumper, between the ego now and a vehicle behind it in the target lane.
double rear_gap_needed_m(double ego_speed_mps, double rear_speed_mps, const RearGapRule& rule);
// The free space's rear vehicle, if it is behind the ego and nearer than the
// rule allows: the bumper-to-bumper gap it has (else none).
std::optional<double> rear_gap_short_m(const LaneChangeProblem& p, const FreeSpace& fs, const RearGapRule& rule);

// A gap of the target lane that the ego can be beside later than the lane
// change's horizon: the first moment, in steps of step_s up to lookahead_s,
// at which some gap between consecutive target-lane vehicles (constant-speed
// prediction) admits the ego's s within the comfort limits, behind its own
// lane's vehicle ahead and before last_s_m, at an average speed of at least
// min_speed_mps (slower, the lane change may not start). Among the gaps open
// then, the one nearest the constant-speed point, behind on ties. The ego
// adjusts its speed toward it (gap_approach_reference) and the lane change
// starts once select_free_space finds the gap within its horizon.
struct GapApproachLimits {
  double lookahead_s = 15.0;
  double step_s = 0.5;
  double min_speed_mps = 5.0;
  double last_s_m = 1e9;  // the light's decision point
};
struct GapApproach {
  double beside_in_s = 0.0;
  double beside_s_m = 0.0;  // the middle of the s the gap admits then
  int rear_vehicle = -1;    // into vehicles, -1: none
  int front_vehicle = -1;
};
std::optional<GapApproach> reach_gap(const LaneChangeProblem& p, double target_lane_half_width_m,
                                     const GapApproachLimits& limits);

// The speed reference (N values) that brings the ego beside the gap: a change
// of speed at the comfort limit to a speed then held, covering the distance in
// the time the approach says.
std::vector<double> gap_approach_reference(const LaneChangeProblem& p, const GapApproach& gap);

// Keeps, of the lane change's obstacles, the `per_side` nearest ahead of the
// ego and behind it in each lane, and the two that bound the free space, and
// renumbers the free space's references. The ego cannot reach a vehicle of a
// lane without passing the nearer ones first; one more than the nearest
// covers a nearer vehicle that the constant-speed prediction lets run into a
// slower one. Each obstacle adds a dual vector and its constraints to the
// OBCA problem: in a dense queue, thirteen of them took Ipopt past its
// one-second limit.
void keep_nearest_obstacles(LaneChangeProblem& p, double lane_width_m, int per_side);

LaneChangeSolution solve_lane_change(const LaneChangeProblem& problem, const NlpSettings& settings);

// Independent check: dynamics, bounds, terminal set, and the distance of every
// planned point to every vehicle's enlarged rectangle (>= d_min).
std::vector<std::string> check_lane_change_plan(const LaneChangeProblem& p, const LaneChangeSolution& plan,
                                                double tolerance);

// Distance from point (s, y) to vehicle m's enlarged rectangle at step i (0 inside).
double distance_to_vehicle_m(const LaneChangeProblem& p, int m, int i, double s_m, double e_y_m);

}  // namespace vil::planner
