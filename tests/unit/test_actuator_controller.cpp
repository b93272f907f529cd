// Step responses of the actuator unit's torque and steering loops against the
// virtual vehicle model. Bounds chosen and stated here:
//   acceleration step 0 -> 1 m/s^2 at 10 m/s: within 5 % after 1.0 s, overshoot < 20 %;
//   curvature step 0 -> 0.01 1/m at 10 m/s: yaw rate within 5 % after 1.5 s, overshoot < 20 %,
//   also with a plant whose steering effectiveness is 0.8 (the adaptive estimate converges to it).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "vil/control/actuator_controller.hpp"
#include "vil/twin/phev_powertrain.hpp"
#include "vil/twin/virtual_vehicle.hpp"

using namespace vil;

namespace {

struct Response {
  double value_at_settle_check = 0.0;
  double peak = 0.0;
};

Response accel_step(double settle_check_s) {
  twin::VirtualVehicle car(twin::VehicleParams{});
  twin::VehicleTruth start;
  start.speed_mps = 10.0;
  start.wheel_torque_nm = car.resistance_force_n(10.0) * car.params().wheel_radius_m;
  car.reset(start);
  control::LongitudinalController ctl(control::LongitudinalParams{});
  ctl.reset(start.wheel_torque_nm);
  Response r;
  const double dt_ctl = 0.01;
  double torque = start.wheel_torque_nm;
  for (int k = 0; k < 300; ++k) {
    const double t = k * dt_ctl;
    torque = ctl.step(dt_ctl, 1.0, car.state().accel_mps2, car.state().speed_mps);
    for (int i = 0; i < 10; ++i) car.step(0.001, torque, 0.0);
    r.peak = std::max(r.peak, car.state().accel_mps2);
    if (std::fabs(t + dt_ctl - settle_check_s) < 1e-9) r.value_at_settle_check = car.state().accel_mps2;
  }
  return r;
}

struct LateralResult {
  double yaw_at_check = 0.0;
  double peak = 0.0;
  double final_yaw = 0.0;
  double k_hat = 0.0;
};

LateralResult curvature_step(double effectiveness, double check_s, double duration_s) {
  twin::VehicleParams vp;
  vp.steering_effectiveness = effectiveness;
  twin::VirtualVehicle car(vp);
  twin::VehicleTruth start;
  start.speed_mps = 10.0;
  start.wheel_torque_nm = car.resistance_force_n(10.0) * vp.wheel_radius_m;
  car.reset(start);
  control::LateralController ctl(control::LateralParams{});
  LateralResult r;
  const double dt_ctl = 0.01;
  for (int k = 0; k * dt_ctl < duration_s; ++k) {
    const double angle = ctl.step(dt_ctl, 0.01, car.state().yaw_rate_radps, car.state().speed_mps);
    for (int i = 0; i < 10; ++i) car.step(0.001, start.wheel_torque_nm, angle);
    r.peak = std::max(r.peak, car.state().yaw_rate_radps);
    if (std::fabs((k + 1) * dt_ctl - check_s) < 1e-9) r.yaw_at_check = car.state().yaw_rate_radps;
  }
  r.final_yaw = car.state().yaw_rate_radps;
  r.k_hat = ctl.effectiveness_estimate();
  return r;
}

}  // namespace

TEST(ActuatorController, AccelerationStepSettlesWithinBoundsThroughTheTorqueLag) {
  const auto r = accel_step(1.0);
  EXPECT_NEAR(r.value_at_settle_check, 1.0, 0.05);
  EXPECT_LT(r.peak, 1.2);
}

TEST(ActuatorController, TorqueIsRangeAndRateLimitedAndDoesNotWindUp) {
  control::LongitudinalParams p;
  control::LongitudinalController ctl(p);
  ctl.reset(0.0);
  double prev = 0.0;
  for (int k = 0; k < 200; ++k) {
    const double t = ctl.step(0.01, 20.0, 0.0, 10.0);  // impossible request: saturates
    EXPECT_LE(t, p.torque_max_nm + 1e-9);
    EXPECT_LE(t - prev, p.torque_rate_nmps * 0.01 + 1e-9);
    prev = t;
  }
  // After saturation, a modest request is met promptly (no integrator wind-up).
  double t = 0.0;
  for (int k = 0; k < 50; ++k) t = ctl.step(0.01, 0.0, 0.0, 10.0);
  EXPECT_LT(t, 500.0);
}

TEST(ActuatorController, CurvatureStepReachesTheYawRateWithinBounds) {
  const auto r = curvature_step(1.0, 1.5, 3.0);
  EXPECT_NEAR(r.yaw_at_check, 0.1, 0.005);
  EXPECT_LT(r.peak, 0.12);
}

TEST(ActuatorController, AdaptiveEstimateLearnsAWeakerSteeringAndRemovesTheError) {
  const auto r = curvature_step(0.8, 1.5, 10.0);
  EXPECT_NEAR(r.k_hat, 0.8, 0.05);
  EXPECT_NEAR(r.final_yaw, 0.1, 0.003);
  EXPECT_LT(r.peak, 0.12);
}

TEST(ActuatorController, SteeringAngleIsRangeAndRateLimited) {
  control::LateralParams p;
  control::LateralController ctl(p);
  double prev = 0.0;
  for (int k = 0; k < 300; ++k) {
    const double a = ctl.step(0.01, 1.0, 0.0, 10.0);
    EXPECT_LE(std::fabs(a), p.angle_max_rad + 1e-12);
    EXPECT_LE(std::fabs(a - prev), p.angle_rate_radps * 0.01 + 1e-12);
    prev = a;
  }
}

namespace {

struct HoverResult {
  int engine_starts = 0;
  double final_speed_mps = 0.0;
};

// 20 s of commands that hover at the coast-down line at 9 m/s, as re-plans
// of a gentle slow-down do: -0.12 and -0.04 m/s^2 in turn every 0.5 s. The
// truth powertrain counts the engine starts (any drive torque above 5.5 m/s).
HoverResult hover_at_the_coast_down_line(double drive_engage_nm) {
  twin::VirtualVehicle car(twin::VehicleParams{});
  twin::VehicleTruth start;
  start.speed_mps = 9.0;
  car.reset(start);
  control::LongitudinalParams p;
  p.drive_engage_nm = drive_engage_nm;
  control::LongitudinalController ctl(p);
  twin::PhevPowertrain powertrain(twin::PowertrainParams{});
  HoverResult r;
  bool engine_on = false;
  for (int k = 0; k < 2000; ++k) {
    const double cmd = (k / 50) % 2 == 0 ? -0.12 : -0.04;
    const double torque = ctl.step(0.01, cmd, car.state().accel_mps2, car.state().speed_mps);
    for (int i = 0; i < 10; ++i) car.step(0.001, torque, 0.0);
    const bool on = powertrain.step(0.01, car.state().wheel_torque_nm, car.state().speed_mps).engine_on;
    r.engine_starts += on && !engine_on ? 1 : 0;
    engine_on = on;
  }
  r.final_speed_mps = car.state().speed_mps;
  return r;
}

}  // namespace

TEST(ActuatorController, TheCoastBandKeepsACommandAtTheCoastDownLineFromTogglingTheEngine) {
  const auto banded = hover_at_the_coast_down_line(control::LongitudinalParams{}.drive_engage_nm);
  const auto unbanded = hover_at_the_coast_down_line(0.0);
  EXPECT_GE(unbanded.engine_starts, 15);  // one per -0.04 half-period (measured: 20; 0 with the band)
  EXPECT_EQ(banded.engine_starts, 0) << unbanded.engine_starts;
  // Coasting through the -0.04 halves: the car is slower by the road load's share, well under 1 m/s.
  EXPECT_LT(banded.final_speed_mps, unbanded.final_speed_mps);
  EXPECT_GT(banded.final_speed_mps, unbanded.final_speed_mps - 1.0);
}

TEST(ActuatorController, ADriveDemandAboveTheCoastBandGoesThroughAndOnceDrivingAnyDoes) {
  control::LongitudinalController ctl(control::LongitudinalParams{});
  ctl.reset(0.0);
  // At 9 m/s the road load is about 58 Nm: cruising (0 m/s^2) from a coast is within the band.
  EXPECT_EQ(ctl.step(0.01, 0.0, 0.0, 9.0), 0.0);
  EXPECT_GT(ctl.step(0.01, 0.2, 0.0, 9.0), 60.0);  // a real push engages
  EXPECT_GT(ctl.step(0.01, 0.0, 0.0, 9.0), 0.0);   // driving: cruise torque goes through
  EXPECT_LT(ctl.step(0.01, -1.0, 0.0, 9.0), 0.0);  // braking
  EXPECT_EQ(ctl.step(0.01, 0.0, 0.0, 9.0), 0.0);   // and from braking, cruise coasts again
}
