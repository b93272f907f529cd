#pragma once

#include <optional>
#include <string>
#include <vector>

namespace vil::twin {

// A vehicle on the lane the ego enters, as SUMO reports it: the front
// bumper's position along the lane.
struct LaneOccupant {
  std::string id;
  double front_m = 0.0;
  double speed_mps = 0.0;
  double length_m = 0.0;
};

// How much room the ego needs around its entry point: each vehicle of a
// pair must be able to shed its excess speed over the one ahead at
// comfort_decel_mps2 and still keep min_gap_m. A SUMO follower also needs
// the distance it covers in its reaction time (Krauss' tau); the ego, under
// the planner's 20 Hz control, is taken to react at once.
struct InsertionGap {
  double min_gap_m = 10.0;  // the planner's d_safe
  double follower_reaction_s = 1.0;
  double comfort_decel_mps2 = 3.0;
};

// Why the ego cannot enter now: the vehicle in the way and the gap it leaves.
struct InsertionBlock {
  std::string vehicle_id;
  double gap_m = 0.0;
  double needed_m = 0.0;
};

// nullopt when the ego (front bumper at ego_front_m, moving at
// ego_speed_mps) can enter among the occupants without anyone braking
// harder than the comfort deceleration; otherwise the first vehicle in the way.
std::optional<InsertionBlock> ego_insertion_block(const std::vector<LaneOccupant>& occupants, double ego_front_m,
                                                  double ego_length_m, double ego_speed_mps, const InsertionGap& gap);

}  // namespace vil::twin
