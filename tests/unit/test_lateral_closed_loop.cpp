// The lateral loop as it runs in the vehicle: tracking MPC (planner PC, 20 Hz)
// -> curvature command -> actuator-unit lateral controller (100 Hz) ->
// steering of the virtual vehicle (1 ms). From a lateral offset and heading
// error, pulling away from a stop, the car must settle on its lane centre.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "planner_test_params.hpp"
#include "vil/control/actuator_controller.hpp"
#include "vil/planner/tracking_mpc.hpp"
#include "vil/twin/virtual_vehicle.hpp"

namespace {

struct LateralRun {
  double max_abs_ey_after_m = 0.0;  // after the settling time
  double final_ey_m = 0.0;
  double final_heading_rad = 0.0;
};

LateralRun pull_away(double e_y0_m, double heading0_rad, double v0_mps, double v_target_mps, double settle_s) {
  vil::planner::TrackingMpcParams mp = vil::planner::test::tracking_mpc();
  vil::planner::TrackingMpc mpc(mp);
  vil::control::LateralController lateral(vil::control::LateralParams{});
  vil::twin::VehicleParams vp;
  vil::twin::VirtualVehicle car(vp);
  vil::twin::VehicleTruth start;
  start.y_m = e_y0_m;
  start.heading_rad = heading0_rad;
  start.speed_mps = v0_mps;
  car.reset(start);
  LateralRun run;
  double kappa_cmd = 0.0, v_ref = v0_mps, angle = 0.0;
  for (int ms = 0; ms < 20000; ++ms) {
    const double t = ms * 1e-3;
    const auto& s = car.state();
    if (ms % 50 == 0) {  // MPC at 20 Hz on a straight reference along the lane centre
      vil::planner::TrackingReference ref;
      for (int k = 0; k <= mp.horizon; ++k) {
        const double vk = std::min(v_target_mps, v_ref + 1.0 * k * mp.dt_s);
        ref.s_m.push_back(s.x_m + vk * k * mp.dt_s);
        ref.v_mps.push_back(vk);
        ref.a_mps2.push_back(vk < v_target_mps ? 1.0 : 0.0);
        ref.kappa_1pm.push_back(0.0);
      }
      kappa_cmd = mpc.step({s.x_m, s.speed_mps, s.y_m, s.heading_rad}, ref).curvature_1pm;
      v_ref = std::min(v_target_mps, v_ref + 0.05);
    }
    if (ms % 10 == 0) {  // actuator loop at 100 Hz
      angle = lateral.step(0.01, kappa_cmd, s.yaw_rate_radps, s.speed_mps);
    }
    const double torque = vp.wheel_radius_m *
                          (vp.mass_kg * (s.speed_mps < v_target_mps ? 1.0 : 0.0) + car.resistance_force_n(s.speed_mps));
    car.step(1e-3, torque, angle);
    if (t > settle_s) {
      run.max_abs_ey_after_m = std::max(run.max_abs_ey_after_m, std::fabs(car.state().y_m));
    }
  }
  run.final_ey_m = car.state().y_m;
  run.final_heading_rad = car.state().heading_rad;
  return run;
}

}  // namespace

TEST(LateralClosedLoop, PullingAwayFromAStopWithAnOffsetSettlesOnTheLaneCentre) {
  const auto r = pull_away(1.5, 0.05, 0.0, 12.0, 12.0);
  std::printf("offset 1.5 m, heading 0.05: max |e_y| after 12 s %.3f m, final %.3f m, heading %.4f rad\n",
              r.max_abs_ey_after_m, r.final_ey_m, r.final_heading_rad);
  EXPECT_LT(r.max_abs_ey_after_m, 0.2);
  EXPECT_LT(std::fabs(r.final_heading_rad), 0.02);
}

TEST(LateralClosedLoop, LargeHeadingErrorAtCrawlSpeedDoesNotGrowIntoAWeave) {
  const auto r = pull_away(1.3, 0.18, 0.5, 12.0, 12.0);
  std::printf("offset 1.3 m, heading 0.18: max |e_y| after 12 s %.3f m, final %.3f m\n", r.max_abs_ey_after_m,
              r.final_ey_m);
  EXPECT_LT(r.max_abs_ey_after_m, 0.2);
}

TEST(LateralClosedLoop, CruisingOffsetIsRemovedWithoutOvershootingIntoTheNextLane) {
  for (const double v : {12.0, 16.0}) {
    const auto r = pull_away(-1.0, 0.0, v, v, 6.0);
    std::printf("offset -1.0 m at %.0f m/s: max |e_y| after 6 s %.3f m\n", v, r.max_abs_ey_after_m);
    EXPECT_LT(r.max_abs_ey_after_m, 0.2) << v << " m/s";
  }
}
