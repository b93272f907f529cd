#include <gtest/gtest.h>

#include "vil/twin/ego_insertion.hpp"

using vil::twin::ego_insertion_block;
using vil::twin::InsertionGap;
using vil::twin::LaneOccupant;

namespace {

constexpr double kEgoFront = 22.25;
constexpr double kEgoLength = 4.5;
constexpr double kEgoSpeed = 10.0;
const InsertionGap kGap{10.0, 1.5, 3.0};

}  // namespace

TEST(EgoInsertion, EmptyLaneIsClear) {
  EXPECT_FALSE(ego_insertion_block({}, kEgoFront, kEgoLength, kEgoSpeed, kGap).has_value());
}

TEST(EgoInsertion, OverlappingVehicleBlocks) {
  const auto block = ego_insertion_block({{"car", 24.0, 14.9, 4.5}}, kEgoFront, kEgoLength, kEgoSpeed, kGap);
  ASSERT_TRUE(block.has_value());
  EXPECT_EQ(block->vehicle_id, "car");
  EXPECT_DOUBLE_EQ(block->gap_m, 0.0);
}

TEST(EgoInsertion, LeaderNeedsMarginPlusHeadwayAtEgoSpeed) {
  // A leader as fast as the ego: 10 m + 1.5 s * 10 m/s = 25 m behind its rear bumper.
  const double rear_at_limit = kEgoFront + 25.0;
  EXPECT_FALSE(
      ego_insertion_block({{"lead", rear_at_limit + 4.5, 10.0, 4.5}}, kEgoFront, kEgoLength, kEgoSpeed, kGap));
  const auto block =
      ego_insertion_block({{"lead", rear_at_limit + 4.4, 10.0, 4.5}}, kEgoFront, kEgoLength, kEgoSpeed, kGap);
  ASSERT_TRUE(block.has_value());
  EXPECT_NEAR(block->needed_m, 25.0, 1e-12);
  EXPECT_NEAR(block->gap_m, 24.9, 1e-9);
}

TEST(EgoInsertion, SlowerLeaderAddsTheEgosBrakingDistance) {
  // Standing leader: 25 m + 10^2 / (2 * 3) m.
  const auto block = ego_insertion_block({{"queue", 60.0, 0.0, 4.5}}, kEgoFront, kEgoLength, kEgoSpeed, kGap);
  ASSERT_TRUE(block.has_value());
  EXPECT_NEAR(block->needed_m, 25.0 + 100.0 / 6.0, 1e-9);
}

TEST(EgoInsertion, FasterFollowerNeedsRoomToSlowDown) {
  // The collisions seen at insertion: a follower at 14.3 m/s a few metres behind.
  const double ego_back = kEgoFront - kEgoLength;
  const double needed = 10.0 + 1.5 * 14.3 + (14.3 * 14.3 - 100.0) / 6.0;
  EXPECT_TRUE(ego_insertion_block({{"follow", ego_back - 5.0, 14.3, 4.5}}, kEgoFront, kEgoLength, kEgoSpeed, kGap));
  EXPECT_FALSE(
      ego_insertion_block({{"follow", ego_back - needed - 0.1, 14.3, 4.5}}, kEgoFront, kEgoLength, kEgoSpeed, kGap));
  const auto block =
      ego_insertion_block({{"follow", ego_back - needed + 0.1, 14.3, 4.5}}, kEgoFront, kEgoLength, kEgoSpeed, kGap);
  ASSERT_TRUE(block.has_value());
  EXPECT_NEAR(block->needed_m, needed, 1e-9);
}

TEST(EgoInsertion, SlowerFollowerNeedsOnlyMarginAndHeadway) {
  const double ego_back = kEgoFront - kEgoLength;
  EXPECT_FALSE(
      ego_insertion_block({{"follow", ego_back - 10.0 - 7.6, 5.0, 4.5}}, kEgoFront, kEgoLength, kEgoSpeed, kGap));
  EXPECT_TRUE(
      ego_insertion_block({{"follow", ego_back - 10.0 - 7.4, 5.0, 4.5}}, kEgoFront, kEgoLength, kEgoSpeed, kGap));
}

TEST(EgoInsertion, FirstBlockingVehicleIsReportedAmongClearOnes) {
  const std::vector<LaneOccupant> lane{{"far_ahead", 200.0, 10.0, 4.5}, {"near_ahead", 30.0, 10.0, 4.5}};
  const auto block = ego_insertion_block(lane, kEgoFront, kEgoLength, kEgoSpeed, kGap);
  ASSERT_TRUE(block.has_value());
  EXPECT_EQ(block->vehicle_id, "near_ahead");
}
