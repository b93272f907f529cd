#include <gtest/gtest.h>

#include "vil/planner/collision_guard.hpp"

using namespace vil::planner;

namespace {

EgoObservation ego_at(double s, double v, int lane = 0, double e_y = 0.0) {
  EgoObservation e;
  e.s_m = s;
  e.speed_mps = v;
  e.lane_index = lane;
  e.e_y_m = e_y;
  return e;
}

}  // namespace

TEST(CollisionGuard, SilentWhenThereIsRoomToStopComfortably) {
  const CollisionGuardParams p;
  const auto d = guard_acceleration(p, ego_at(0, 10), {ObservedVehicle{0, 60.0, 0.0, 0.0, 4.6, 1.8}}, 0.5);
  EXPECT_FALSE(d.intervened);
  EXPECT_DOUBLE_EQ(d.accel_mps2, 0.5);
}

TEST(CollisionGuard, BrakesForACutInCloseAhead) {
  const CollisionGuardParams p;
  // 10 m/s toward a car standing 12 m ahead (bumper gap 7.4 m): 100 / (2 * 5.4) = 9.3 m/s2 needed, capped at 6.
  const auto d = guard_acceleration(p, ego_at(0, 10), {ObservedVehicle{0, 12.0, 0.0, 0.0, 4.6, 1.8}}, 1.0);
  EXPECT_TRUE(d.intervened);
  EXPECT_DOUBLE_EQ(d.accel_mps2, -6.0);
}

TEST(CollisionGuard, ANeighbourLaneCarOrOneBehindOrFasterIsIgnored) {
  const CollisionGuardParams p;
  const std::vector<ObservedVehicle> others = {ObservedVehicle{1, 8.0, 0.0, 0.0, 4.6, 1.8},    // next lane
                                               ObservedVehicle{0, -8.0, 0.0, 0.0, 4.6, 1.8},   // behind
                                               ObservedVehicle{0, 8.0, 0.0, 12.0, 4.6, 1.8}};  // ahead but pulling away
  EXPECT_FALSE(guard_acceleration(p, ego_at(0, 10), others, 0.0).intervened);
}

TEST(CollisionGuard, ACarInTheLaneTheEgoIsDriftingIntoCounts) {
  const CollisionGuardParams p;
  // Mid lane change: the ego's centre is 1.6 m left of lane 0's centre, the car in lane 1 is ahead.
  const auto d = guard_acceleration(p, ego_at(0, 4, 0, 1.6), {ObservedVehicle{1, 7.0, 0.0, 0.0, 4.6, 1.8}}, 0.0);
  EXPECT_TRUE(d.intervened);
  EXPECT_LT(d.accel_mps2, -3.0);
}
