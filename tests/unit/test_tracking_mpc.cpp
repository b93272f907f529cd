#include <gtest/gtest.h>

#include <cmath>

#include "planner_test_params.hpp"
#include "vil/planner/tracking_mpc.hpp"

using namespace vil::planner;

namespace {

// Reference: constant speed v_ref along a straight path from s0, sampled at the MPC's dt.
TrackingReference straight(double s0, double v_ref, const TrackingMpcParams& p) {
  TrackingReference r;
  for (int k = 0; k <= p.horizon; ++k) {
    r.s_m.push_back(s0 + v_ref * p.dt_s * k);
    r.v_mps.push_back(v_ref);
    r.a_mps2.push_back(0.0);
    r.kappa_1pm.push_back(0.0);
  }
  return r;
}

}  // namespace

TEST(TrackingMpc, ClosedLoopConvergesToTheReferenceWithinBounds) {
  TrackingMpcParams p = test::tracking_mpc();
  TrackingMpc mpc(p);
  TrackingState x{0.0, 6.0, 1.0, 0.0};  // 4 m/s slow and 1 m to the side
  double s_ref = 0.0;
  const double v_ref = 10.0;
  for (int step = 0; step < 300; ++step) {
    const auto cmd = mpc.step(x, straight(s_ref, v_ref, p));
    EXPECT_GE(cmd.accel_mps2, p.accel_min_mps2 - 1e-9);
    EXPECT_LE(cmd.accel_mps2, p.accel_max_mps2 + 1e-9);
    EXPECT_LE(std::fabs(cmd.curvature_1pm), p.curvature_abs_max_1pm + 1e-9);
    EXPECT_NEAR(cmd.yaw_rate_radps, x.v_mps * cmd.curvature_1pm, 1e-12);
    // Plant: the same kinematics the controller assumes, exact (non-linearised) lateral part.
    x.s_m += p.dt_s * x.v_mps;
    x.e_y_m += p.dt_s * x.v_mps * std::sin(x.e_psi_rad);
    x.e_psi_rad += p.dt_s * x.v_mps * cmd.curvature_1pm;
    x.v_mps += p.dt_s * cmd.accel_mps2;
    s_ref += p.dt_s * v_ref;
  }
  EXPECT_NEAR(x.v_mps, v_ref, 0.05);
  EXPECT_NEAR(x.e_y_m, 0.0, 0.05);
  EXPECT_NEAR(x.e_psi_rad, 0.0, 0.01);
  EXPECT_NEAR(x.s_m - s_ref, 0.0, 0.5);
}

TEST(TrackingMpc, LargeSpeedErrorSaturatesAtTheAccelerationBound) {
  TrackingMpcParams p = test::tracking_mpc();
  TrackingMpc mpc(p);
  const auto cmd = mpc.step(TrackingState{0.0, 0.0, 0.0, 0.0}, straight(0.0, 13.0, p));
  EXPECT_NEAR(cmd.accel_mps2, p.accel_max_mps2, 1e-6);
}

TEST(TrackingMpc, FeedforwardIsKeptWhenTrackingIsPerfect) {
  TrackingMpcParams p = test::tracking_mpc();
  TrackingMpc mpc(p);
  TrackingReference r = straight(0.0, 10.0, p);
  for (int k = 0; k <= p.horizon; ++k) {
    r.a_mps2[static_cast<std::size_t>(k)] = 1.0;
    r.v_mps[static_cast<std::size_t>(k)] = 10.0 + p.dt_s * k;
    r.s_m[static_cast<std::size_t>(k)] = 10.0 * p.dt_s * k + 0.5 * (p.dt_s * k) * (p.dt_s * k - p.dt_s);
    r.kappa_1pm[static_cast<std::size_t>(k)] = 0.02;
  }
  const auto cmd = mpc.step(TrackingState{0.0, 10.0, 0.0, 0.0}, r);
  EXPECT_NEAR(cmd.accel_mps2, 1.0, 0.05);
  EXPECT_NEAR(cmd.curvature_1pm, 0.02, 0.002);
}
