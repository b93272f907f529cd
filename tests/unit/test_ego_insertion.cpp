#include <gtest/gtest.h>

#include "vil/twin/ego_insertion.hpp"

using vil::twin::ego_insertion_block;
using vil::twin::InsertionGap;
using vil::twin::LaneOccupant;

namespace {

constexpr double kEgoFront = 22.25;
constexpr double kEgoLength = 4.5;
constexpr double kEgoSpeed = 10.0;
const InsertionGap kGap{10.0, 1.0, 3.0};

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

TEST(EgoInsertion, LeaderAsFastAsTheEgoNeedsOnlyTheMargin) {
  const double rear_at_limit = kEgoFront + 10.0;
  EXPECT_FALSE(ego_insertion_block({{"lead", rear_at_limit + 4.5, 10.0, 4.5}}, kEgoFront, kEgoLength, kEgoSpeed, kGap));
  const auto block =
      ego_insertion_block({{"lead", rear_at_limit + 4.4, 10.0, 4.5}}, kEgoFront, kEgoLength, kEgoSpeed, kGap);
  ASSERT_TRUE(block.has_value());
  EXPECT_NEAR(block->needed_m, 10.0, 1e-12);
  EXPECT_NEAR(block->gap_m, 9.9, 1e-9);
}

TEST(EgoInsertion, SlowerLeaderAddsTheEgosBrakingDistance) {
  // The case scenario's truck: 6 m/s, its rear 28 m ahead; 10 m + (100 - 36) / 6 m = 20.7 m is enough.
  EXPECT_FALSE(ego_insertion_block({{"truck", kEgoFront + 40.0, 6.0, 12.0}}, kEgoFront, kEgoLength, kEgoSpeed, kGap));
  // Standing leader: 10 m + 10^2 / (2 * 3) m.
  const auto block = ego_insertion_block({{"queue", 40.0, 0.0, 4.5}}, kEgoFront, kEgoLength, kEgoSpeed, kGap);
  ASSERT_TRUE(block.has_value());
  EXPECT_NEAR(block->needed_m, 10.0 + 100.0 / 6.0, 1e-9);
}

TEST(EgoInsertion, FasterFollowerNeedsItsReactionAndBrakingDistance) {
  // The collisions seen at insertion: a follower at 14.3 m/s a few metres behind.
  const double ego_back = kEgoFront - kEgoLength;
  const double needed = 10.0 + 1.0 * 14.3 + (14.3 * 14.3 - 100.0) / 6.0;
  EXPECT_TRUE(ego_insertion_block({{"follow", ego_back - 5.0, 14.3, 4.5}}, kEgoFront, kEgoLength, kEgoSpeed, kGap));
  EXPECT_FALSE(
      ego_insertion_block({{"follow", ego_back - needed - 0.1, 14.3, 4.5}}, kEgoFront, kEgoLength, kEgoSpeed, kGap));
  const auto block =
      ego_insertion_block({{"follow", ego_back - needed + 0.1, 14.3, 4.5}}, kEgoFront, kEgoLength, kEgoSpeed, kGap);
  ASSERT_TRUE(block.has_value());
  EXPECT_NEAR(block->needed_m, needed, 1e-9);
}

TEST(EgoInsertion, SlowerFollowerNeedsMarginAndReactionDistance) {
  const double ego_back = kEgoFront - kEgoLength;
  EXPECT_FALSE(
      ego_insertion_block({{"follow", ego_back - 10.0 - 5.1, 5.0, 4.5}}, kEgoFront, kEgoLength, kEgoSpeed, kGap));
  EXPECT_TRUE(
      ego_insertion_block({{"follow", ego_back - 10.0 - 4.9, 5.0, 4.5}}, kEgoFront, kEgoLength, kEgoSpeed, kGap));
}

TEST(EgoInsertion, FirstBlockingVehicleIsReportedAmongClearOnes) {
  const std::vector<LaneOccupant> lane{{"far_ahead", 200.0, 10.0, 4.5}, {"near_ahead", 35.0, 10.0, 4.5}};
  const auto block = ego_insertion_block(lane, kEgoFront, kEgoLength, kEgoSpeed, kGap);
  ASSERT_TRUE(block.has_value());
  EXPECT_EQ(block->vehicle_id, "near_ahead");
}
