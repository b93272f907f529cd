// The virtual vehicle's CAN side: its by-wire watchdog on silence, and a
// car released by the actuator unit (commands without `enable`) held on the
// brake without a fault report.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "vil/twin/vehicle_can_link.hpp"
#include "vil_dbc.hpp"

namespace dbc = vil::can::dbc;

namespace {

constexpr std::int64_t kMs = 1'000'000;

struct Drive {
  vil::twin::VehicleCanLink link{vil::twin::VehicleParams{}, vil::twin::VehicleLinkParams{}};
  std::int64_t now_ns = 0;
  std::uint8_t counter = 0;
  double peak_jerk_mps3 = 0.0, last_accel_mps2 = 0.0;

  // One 10 ms period; `command` false: no frame at all. Returns STEER_DRIVER's ActuatorFault.
  bool step(bool command, bool enable, double torque_nm) {
    std::vector<vil::can::CanFrame> in, out;
    if (command) {
      vil::can::CanFrame f;
      EXPECT_TRUE(dbc::encode(dbc::ActCmd{torque_nm, 0.0, enable}, counter++ & 0x0F, f).ok());
      in.push_back(f);
    }
    now_ns += 10 * kMs;
    link.step(now_ns, 0.01, in, out, false);
    const double a = link.truth().accel_mps2;
    if (link.truth().speed_mps > 0.5) peak_jerk_mps3 = std::max(peak_jerk_mps3, std::fabs(a - last_accel_mps2) / 0.01);
    last_accel_mps2 = a;
    for (const auto& f : out) {
      dbc::SteerDriver s;
      std::uint8_t c = 0;
      if (f.id == dbc::SteerDriver::kId && dbc::decode(f, s, c).ok()) return s.actuator_fault;
    }
    ADD_FAILURE() << "no STEER_DRIVER frame";
    return false;
  }
  void drive_to_speed() {
    for (int i = 0; i < 500; ++i) step(true, true, 800.0);
    ASSERT_GT(link.truth().speed_mps, 5.0);
  }
};

}  // namespace

TEST(VehicleCanLink, SilenceAfterAnEngagementIsTheWatchdogAndIsReported) {
  Drive d;
  d.drive_to_speed();
  bool fault = false;
  for (int i = 0; i < 20; ++i) fault = d.step(false, false, 0.0);
  EXPECT_TRUE(fault);
  EXPECT_TRUE(d.link.watchdog_braking());
  EXPECT_EQ(d.link.counters().watchdog_activations, 1U);
}

TEST(VehicleCanLink, ACarReleasedByTheActuatorUnitIsHeldOnTheBrakeWithoutAFault) {
  Drive d;
  d.drive_to_speed();
  bool fault = false;
  for (int i = 0; i < 1000; ++i) fault = fault || d.step(true, false, 0.0);
  EXPECT_FALSE(fault) << "releasing the car is not a by-wire fault";
  EXPECT_FALSE(d.link.watchdog_braking());
  EXPECT_EQ(d.link.counters().watchdog_activations, 0U);
  EXPECT_LT(d.link.truth().speed_mps, 0.01) << "held at standstill";
  EXPECT_LT(d.peak_jerk_mps3, 5.5) << "the stop from speed keeps the watchdog's jerk bound";
  for (int i = 0; i < 50; ++i) d.step(true, true, 800.0);
  EXPECT_GT(d.link.truth().speed_mps, 0.1) << "engaged again, it drives";
}
