#include <gtest/gtest.h>

#include "vil/planner/cruise_plan.hpp"

using namespace vil::planner;

TEST(CruisePlan, HasFiftyPointsTenthOfASecondApartAndRespectsLimits) {
  CruiseLimits lim;
  const auto plan = plan_cruise({0.0, 5.0, 0}, 13.9, lim);
  ASSERT_EQ(plan.size(), 50u);
  for (std::size_t k = 0; k < plan.size(); ++k) {
    EXPECT_NEAR(plan[k].t_s, 0.1 * static_cast<double>(k), 1e-12);
    EXPECT_LE(plan[k].accel_mps2, lim.accel_max_mps2 + 1e-12);
    EXPECT_GE(plan[k].accel_mps2, -lim.decel_max_mps2 - 1e-12);
    EXPECT_LE(plan[k].speed_mps, 13.9 + 1e-9);
    if (k > 0) {
      EXPECT_GT(plan[k].s_m, plan[k - 1].s_m);
    }
  }
  EXPECT_GT(plan.back().speed_mps, 5.0);
}

TEST(CruisePlan, TrackingAddsFeedbackOnTheSpeedError) {
  const auto plan = plan_cruise({0.0, 10.0, 0}, 10.0, CruiseLimits{});
  EXPECT_NEAR(track_plan_accel(plan, 1.0, 10.0, 0.5), 0.0, 1e-12);
  EXPECT_NEAR(track_plan_accel(plan, 1.0, 9.0, 0.5), 0.5, 1e-12);
}
