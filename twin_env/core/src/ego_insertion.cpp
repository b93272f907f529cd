#include "vil/twin/ego_insertion.hpp"

#include <algorithm>

namespace vil::twin {

namespace {

// The gap the rear vehicle of a pair needs: a standstill margin, the
// distance it covers before it reacts, and the distance to shed its excess
// speed over the front one.
double needed_gap_m(double rear_speed_mps, double front_speed_mps, double reaction_s, const InsertionGap& gap) {
  const double excess = std::max(0.0, rear_speed_mps * rear_speed_mps - front_speed_mps * front_speed_mps);
  return gap.min_gap_m + reaction_s * rear_speed_mps + excess / (2.0 * gap.comfort_decel_mps2);
}

}  // namespace

std::optional<InsertionBlock> ego_insertion_block(const std::vector<LaneOccupant>& occupants, double ego_front_m,
                                                  double ego_length_m, double ego_speed_mps, const InsertionGap& gap) {
  const double ego_back_m = ego_front_m - ego_length_m;
  for (const auto& v : occupants) {
    const double back_m = v.front_m - v.length_m;
    if (back_m >= ego_front_m) {
      const double needed = needed_gap_m(ego_speed_mps, v.speed_mps, 0.0, gap);
      if (back_m - ego_front_m < needed) {
        return InsertionBlock{v.id, back_m - ego_front_m, needed};
      }
    } else if (v.front_m <= ego_back_m) {
      const double needed = needed_gap_m(v.speed_mps, ego_speed_mps, gap.follower_reaction_s, gap);
      if (ego_back_m - v.front_m < needed) {
        return InsertionBlock{v.id, ego_back_m - v.front_m, needed};
      }
    } else {
      return InsertionBlock{v.id, 0.0, needed_gap_m(ego_speed_mps, v.speed_mps, 0.0, gap)};
    }
  }
  return std::nullopt;
}

}  // namespace vil::twin
