#pragma once

// A systematic lane planner (after Kim, Choi, Joa, Lee, Lim, Moura and
// Borrelli, "Energy-Aware Lane Planning for Connected Electric Vehicles in
// Urban Traffic", 2025): over the next lights, every sequence of lanes, and
// at each light the ways of reaching it (passing in a green at the lane's
// speed, slowing to roll up as a green opens, stopping to wait), costed by
// predicted energy (the paper's eq. 2 model, with the engine restart that a
// slow-down and a re-acceleration cost) and travel time. The least-cost plan
// gives the lane to be in at the next light and when to arrive there. Pure and
// deterministic.

#include <vector>

#include "vil/planner/vehicle_params.hpp"

namespace vil::planner {

struct GreenWindow {
  double begin_s = 0.0, end_s = 0.0;  // from now
};

// One light ahead, per lane (index = lane counted from the right).
struct PlannedLight {
  double stop_line_s_m = 0.0;
  std::vector<std::vector<GreenWindow>> green_by_lane;  // empty for a lane: no green known
  double known_until_s = 0.0;                           // past this the SPaT says nothing
  std::vector<int> queued_by_lane;    // vehicles ahead of the ego before this line and after the previous one
  std::vector<bool> blocked_by_lane;  // a lane that does not discharge in this light's green
};

struct LanePlanInput {
  double ego_s_m = 0.0, ego_speed_mps = 0.0;
  int current_lane = 0;
  double speed_limit_mps = 13.9;
  // Per lane, the speed it lets the ego drive to the first light at: a slower vehicle ahead holds it to its speed.
  std::vector<double> lane_speed_mps;
  std::vector<PlannedLight> lights;  // nearest first
  bool keep_lane = false;            // plan the arrivals in the current lane only
  // The lane to be in at the next light, where that is settled (-1: to be
  // planned): the target of a lane change under way, or the current lane
  // while the ego is too slow for a lane change to start.
  int next_light_lane = -1;
  // The lane the previous plan chose for the next light (-1: none): another
  // costs a lane change more, so that estimates a little apart between two
  // plans do not turn a lane change back.
  int previous_target_lane = -1;
};

// The fields planner.yaml's `lane_planner` sets have no value here.
struct LanePlannerParams {
  int lights{};
  // What a second of travel time is worth in joules of energy (the planner's
  // exchange rate between its two costs).
  double time_weight_j_per_s{};
  double lane_change_cost_j{};
  // Keep right except to pass, as traffic law asks: each light passed in a
  // lane left of the rightmost costs this much. The left lane is also where
  // left-turners wait for their arrow.
  double keep_right_cost_j{};
  // The twin's powertrain charges each engine start 1 g of fuel (42.6 kJ);
  // the engine starts to drive again after a coast or a stop.
  double engine_restart_j{};
  double accel_mps2 = 1.5;             // re-acceleration, as the lane selector's start-up
  double min_rolling_speed_mps = 3.0;  // a timed arrival slower than this is a stop (TimedApproachParams)
  double start_up_lost_time_s = 2.0;   // queue discharge, as the lane selector's
  double saturation_headway_s = 2.0;
  // Past what the SPaT says, a light is red on arrival with this probability, for as long as half a red.
  double unknown_red_probability = 0.5;
  double unknown_red_wait_s = 15.0;
  // The lane keeping's timed approach also aims at the plan's arrival at the
  // next line; false: at the queue model's held point only (the timed
  // approach of energy_only_timed).
  bool times_arrival{};
  // A vehicle ahead signalling a left turn waits at the line for its arrow:
  // its lane does not discharge in the through green.
  bool left_turners_block{};
  // Vehicles ahead slower than this before a line are counted in its queue.
  double queue_speed_mps = 2.0;
};

enum class LightApproach { kPass, kTimed, kStop, kUnknown };

struct LanePlan {
  bool found = false;
  std::vector<int> lanes;  // per light planned, the lane the ego passes it in
  LightApproach next_approach = LightApproach::kPass;
  double next_arrival_s = 0.0;  // at the next light's line, from now
  double cost = 0.0, energy_j = 0.0, time_s = 0.0;
  int lane_changes = 0;
  int sequences = 0;  // plans costed
};

LanePlan plan_lanes(const LanePlanInput& in, const LanePlannerParams& params, const PointMassParams& vehicle,
                    const EnergyModel& energy);

const char* to_string(LightApproach a);

}  // namespace vil::planner
