// The end-to-end checks of the actuator unit's inputs: the AUTOSAR-style
// state machine over a window of checks, and the vehicle's CAN frames read
// into per-message receipts.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>

#include "vil/safety/e2e_check.hpp"
#include "vil/safety/fail_safe.hpp"
#include "vil/safety/vehicle_frames.hpp"

using namespace vil::safety;
namespace dbc = vil::can::dbc;

namespace {

// Window 10; two OK to start; one error tolerated while VALID; none to recover.
constexpr E2eLimits kLimits{10, 2, 0, 1, 1, 2, 0};

E2eState feed(E2eCheck& c, E2eStatus s, int times) {
  for (int i = 0; i < times; ++i) c.update(s);
  return c.state();
}

vil::can::CanFrame dynamics_frame(std::uint8_t counter, double speed_mps) {
  vil::can::CanFrame f;
  EXPECT_TRUE(dbc::encode(dbc::VehicleDynamics{speed_mps, 0.0, 0.0}, counter, f).ok());
  return f;
}

}  // namespace

TEST(E2eCheck, StaysNoDataUntilAGoodMessageThenNeedsTheMinimumOfGoodOnes) {
  E2eCheck c(kLimits);
  EXPECT_EQ(feed(c, E2eStatus::kNoNewData, 5), E2eState::kNoData);
  EXPECT_EQ(feed(c, E2eStatus::kError, 3), E2eState::kNoData);
  EXPECT_EQ(c.errors_total(), 3U) << "errors before the first good message are counted";
  EXPECT_EQ(feed(c, E2eStatus::kOk, 1), E2eState::kInit);
  EXPECT_EQ(feed(c, E2eStatus::kOk, 1), E2eState::kValid);
}

TEST(E2eCheck, AnErrorWhileStartingIsInvalid) {
  E2eCheck c(kLimits);
  c.update(E2eStatus::kOk);
  EXPECT_EQ(c.update(E2eStatus::kError), E2eState::kInvalid);
}

TEST(E2eCheck, ValidToleratesTheMaximumOfErrorsInTheWindowAndNotOneMore) {
  E2eCheck c(kLimits);
  feed(c, E2eStatus::kOk, 10);
  EXPECT_EQ(c.update(E2eStatus::kError), E2eState::kValid);
  EXPECT_EQ(feed(c, E2eStatus::kOk, 8), E2eState::kValid);
  EXPECT_EQ(c.error_count(), 1);
  EXPECT_EQ(c.update(E2eStatus::kError), E2eState::kInvalid) << "two errors within 10 checks";
}

TEST(E2eCheck, ErrorsFurtherApartThanTheWindowAreEachTolerated) {
  E2eCheck c(kLimits);
  feed(c, E2eStatus::kOk, 10);
  for (int round = 0; round < 5; ++round) {
    EXPECT_EQ(c.update(E2eStatus::kError), E2eState::kValid) << round;
    EXPECT_EQ(feed(c, E2eStatus::kOk, 9), E2eState::kValid);
    EXPECT_EQ(c.error_count(), 1) << "still in the window";
    c.update(E2eStatus::kOk);
    EXPECT_EQ(c.error_count(), 0) << "the error left the window";
  }
  EXPECT_EQ(c.errors_total(), 5U);
}

TEST(E2eCheck, InvalidRecoversOnlyOnceTheErrorsLeftTheWindow) {
  E2eCheck c(kLimits);
  feed(c, E2eStatus::kOk, 10);
  feed(c, E2eStatus::kError, 2);
  ASSERT_EQ(c.state(), E2eState::kInvalid);
  EXPECT_EQ(feed(c, E2eStatus::kOk, 8), E2eState::kInvalid) << "the errors are still in the window";
  EXPECT_EQ(c.update(E2eStatus::kOk), E2eState::kInvalid);
  EXPECT_EQ(c.update(E2eStatus::kOk), E2eState::kValid);
}

TEST(E2eCheck, NoNewDataCountsNeitherWayButTakesItsPlaceInTheWindow) {
  E2eCheck c(kLimits);
  feed(c, E2eStatus::kOk, 10);
  EXPECT_EQ(feed(c, E2eStatus::kNoNewData, 9), E2eState::kValid);
  EXPECT_EQ(c.ok_count(), 1);
  EXPECT_EQ(c.update(E2eStatus::kNoNewData), E2eState::kInvalid) << "no good message left in the window";
}

TEST(E2eCheck, LimitsThatCannotWorkAreNamed) {
  EXPECT_FALSE(e2e_limits_error(kLimits));
  EXPECT_NE(e2e_limits_error({0, 1, 0, 1, 0, 1, 0}).value_or("").find("window 0"), std::string::npos);
  EXPECT_NE(e2e_limits_error({kE2eMaxWindow + 1, 1, 0, 1, 0, 1, 0}).value_or("").find("window"), std::string::npos);
  EXPECT_NE(e2e_limits_error({10, 1, 0, 1, 11, 1, 0}).value_or("").find("max_error_valid 11"), std::string::npos);
  EXPECT_NE(e2e_limits_error({10, 0, 0, 1, 0, 1, 0}).value_or("").find("min_ok_init"), std::string::npos);
}

TEST(VehicleFrames, GoodFramesAreDecodedAndCountedPerMessage) {
  VehicleFrames frames(2);
  for (std::uint8_t k = 0; k < 3; ++k) {
    const auto r = frames.receive(dynamics_frame(k, 10.0 + k), 100 + k);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->message, CanMessage::kVehicleDynamics);
    EXPECT_TRUE(r->good);
  }
  EXPECT_DOUBLE_EQ(frames.feedback().dynamics.vehicle_speed_mps, 12.0);
  EXPECT_EQ(frames.feedback().dynamics_ns, 102);
  const auto receipts = frames.take_receipts();
  const auto& dyn = receipts[static_cast<std::size_t>(CanMessage::kVehicleDynamics)];
  EXPECT_EQ(dyn.good, 3);
  EXPECT_EQ(dyn.last_good_ns, 102);
  EXPECT_EQ(receipts[static_cast<std::size_t>(CanMessage::kWheelSpeeds)].good, 0);
  EXPECT_EQ(frames.take_receipts()[static_cast<std::size_t>(CanMessage::kVehicleDynamics)].good, 0)
      << "each step starts afresh";
}

TEST(VehicleFrames, ABadFrameChangesNoValueAndIsCountedAsWhatItIs) {
  VehicleFrames frames(2);
  ASSERT_TRUE(frames.receive(dynamics_frame(0, 10.0), 1)->good);
  auto corrupt = dynamics_frame(1, 30.0);
  corrupt.data[0] ^= 0xFF;
  EXPECT_FALSE(frames.receive(corrupt, 2)->good);
  auto short_frame = dynamics_frame(1, 30.0);
  short_frame.dlc = 7;
  EXPECT_FALSE(frames.receive(short_frame, 3)->good);
  EXPECT_FALSE(frames.receive(dynamics_frame(0, 30.0), 4)->good) << "a repeated counter";
  EXPECT_DOUBLE_EQ(frames.feedback().dynamics.vehicle_speed_mps, 10.0);
  const auto dyn = frames.take_receipts()[static_cast<std::size_t>(CanMessage::kVehicleDynamics)];
  EXPECT_EQ(dyn.good, 1);
  EXPECT_EQ(dyn.bad_checksum, 2);
  EXPECT_EQ(dyn.bad_counter, 1);
}

TEST(VehicleFrames, OneLostFrameMayBeSkippedButNotMore) {
  VehicleFrames frames(2);
  ASSERT_TRUE(frames.receive(dynamics_frame(14, 10.0), 1)->good);
  EXPECT_TRUE(frames.receive(dynamics_frame(0, 10.0), 2)->good) << "15 was lost: the counter wraps past it";
  EXPECT_FALSE(frames.receive(dynamics_frame(3, 10.0), 3)->good) << "two lost";
  EXPECT_FALSE(frames.receive(vil::can::CanFrame{0x123, false, 8, {}, 0}, 4)) << "an id the unit does not read";
}

TEST(VehicleFrames, WheelSpeedsAndTheActuatorFaultCountOnlyFromGoodFrames) {
  VehicleFrames frames(2);
  vil::can::CanFrame wheels, steer;
  ASSERT_TRUE(dbc::encode(dbc::WheelSpeeds{5.0, 5.0, 5.0, 5.0}, 0, wheels).ok());
  auto corrupt_wheels = wheels;
  corrupt_wheels.data[1] ^= 0xFF;
  EXPECT_FALSE(frames.receive(corrupt_wheels, 1)->good);
  EXPECT_FALSE(frames.feedback().wheels_seen) << "no good wheel frame yet";
  EXPECT_TRUE(frames.receive(wheels, 2)->good);
  EXPECT_TRUE(frames.feedback().wheels_seen);
  EXPECT_DOUBLE_EQ(frames.wheel_speed_mean_mps(), 5.0);

  ASSERT_TRUE(dbc::encode(dbc::SteerDriver{0.0, 0.0, false, true, 0.0}, 0, steer).ok());
  EXPECT_TRUE(frames.receive(steer, 3)->good);
  EXPECT_TRUE(frames.take_actuator_fault());
  EXPECT_FALSE(frames.take_actuator_fault()) << "reported once";
  auto corrupt_steer = steer;
  corrupt_steer.data[0] ^= 0xFF;
  EXPECT_FALSE(frames.receive(corrupt_steer, 4)->good);
  EXPECT_FALSE(frames.take_actuator_fault()) << "a corrupt frame reports nothing";
}

TEST(VehicleFrames, TheTenHertzEnergyMessageIsReadAndItsTimeoutIsFiveOfItsCycles) {
  VehicleFrames frames(2);
  vil::can::CanFrame energy;
  ASSERT_TRUE(dbc::encode(dbc::PowertrainEnergy{1.5, 300.0, -20.0}, 0, energy).ok());
  const auto r = frames.receive(energy, 7);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->message, CanMessage::kPowertrainEnergy);
  EXPECT_NEAR(frames.feedback().energy.fuel_flow_gps, 1.5, 0.01);
  EXPECT_EQ(cycle_time_ns(CanMessage::kPowertrainEnergy), 100'000'000);
  EXPECT_EQ(cycle_time_ns(CanMessage::kVehicleDynamics), 10'000'000);
}

// Every state, reason and message has its own name: what actuator/status and the drills read.
TEST(SafetyNames, EveryEnumeratorHasItsOwnName) {
  std::set<std::string> names;
  for (int r = 0; r < kReasonCount; ++r) names.insert(to_string(static_cast<Reason>(r)));
  EXPECT_EQ(names.size(), static_cast<std::size_t>(kReasonCount));
  std::set<std::string> states;
  for (int s = 0; s <= static_cast<int>(SafetyState::kManual); ++s)
    states.insert(to_string(static_cast<SafetyState>(s)));
  EXPECT_EQ(states.size(), 6U);
  std::set<std::string> checks;
  for (int s = 0; s <= static_cast<int>(E2eState::kInvalid); ++s) checks.insert(to_string(static_cast<E2eState>(s)));
  EXPECT_EQ(checks, (std::set<std::string>{"NODATA", "INIT", "VALID", "INVALID"}));
  std::set<std::string> messages;
  for (const auto m : kCanMessages) messages.insert(to_string(m));
  EXPECT_EQ(messages, (std::set<std::string>{"WHEEL_SPEEDS", "VEHICLE_DYNAMICS", "STEER_DRIVER", "POWERTRAIN_ENERGY"}));
  for (const auto& n : names) EXPECT_NE(n, "?");
  for (const auto& n : states) EXPECT_NE(n, "?");
}

// Every message's frames go through the same decode and counter checks:
// a corrupt frame and a repeated counter are counted for each of them.
TEST(VehicleFrames, EachMessagesCorruptFramesAndRepeatedCountersAreCounted) {
  vil::can::CanFrame frame[4];
  ASSERT_TRUE(dbc::encode(dbc::WheelSpeeds{5.0, 5.0, 5.0, 5.0}, 0, frame[0]).ok());
  ASSERT_TRUE(dbc::encode(dbc::VehicleDynamics{5.0, 0.0, 0.0}, 0, frame[1]).ok());
  ASSERT_TRUE(dbc::encode(dbc::SteerDriver{0.0, 0.0, false, false, 0.0}, 0, frame[2]).ok());
  ASSERT_TRUE(dbc::encode(dbc::PowertrainEnergy{1.5, 300.0, -20.0}, 0, frame[3]).ok());
  for (const auto& good : frame) {
    VehicleFrames frames(2);
    auto corrupt = good;
    corrupt.data[0] ^= 0xFF;
    const auto bad = frames.receive(corrupt, 1);
    ASSERT_TRUE(bad);
    EXPECT_FALSE(bad->good) << to_string(bad->message);
    EXPECT_TRUE(frames.receive(good, 2)->good) << to_string(bad->message);
    EXPECT_FALSE(frames.receive(good, 3)->good) << to_string(bad->message) << ": a repeated counter";
    const auto receipt = frames.take_receipts()[static_cast<std::size_t>(bad->message)];
    EXPECT_EQ(receipt.bad_checksum, 1) << to_string(bad->message);
    EXPECT_EQ(receipt.bad_counter, 1) << to_string(bad->message);
    EXPECT_EQ(receipt.good, 1) << to_string(bad->message);
  }
}

TEST(VehicleFrames, AnActuatorFaultAlreadyReportedStaysReportedUntilTaken) {
  VehicleFrames frames(2);
  vil::can::CanFrame first, second;
  ASSERT_TRUE(dbc::encode(dbc::SteerDriver{0.0, 0.0, false, true, 0.0}, 0, first).ok());
  ASSERT_TRUE(dbc::encode(dbc::SteerDriver{0.0, 0.0, false, false, 0.0}, 1, second).ok());
  EXPECT_TRUE(frames.receive(first, 1)->good);
  EXPECT_TRUE(frames.receive(second, 2)->good);
  EXPECT_TRUE(frames.take_actuator_fault()) << "a later frame without the fault does not clear it";
}

TEST(E2eCheck, ANegativeCountAndAnInvalidStateThatNeedsNoGoodCheckAreNamed) {
  EXPECT_NE(e2e_limits_error({10, 1, -1, 1, 0, 1, 0}).value_or("").find("max_error_init -1"), std::string::npos);
  EXPECT_NE(e2e_limits_error({10, 1, 0, 1, 0, 0, 0}).value_or("").find("min_ok_invalid must be at least 1"),
            std::string::npos);
}

// The pure predicates' operands each decide on their own.
TEST(SafetyPredicates, EachOperandOfTheCommandAndPlannerChecksDecides) {
  EXPECT_FALSE(is_fault(Reason::kNone));
  EXPECT_FALSE(is_fault(Reason::kDriverBrake)) << "an override is a transition's reason, not a fault";
  EXPECT_TRUE(is_fault(Reason::kVehicleActuatorFault));
  SafetyLimits lim{};
  lim.accel_min_mps2 = -8.0;
  lim.accel_max_mps2 = 4.0;
  lim.curvature_abs_max_1pm = 0.2;
  lim.heartbeat_timeout_ns = 1'000'000'000;
  CommandSample c;
  c.curvature_1pm = std::nan("");
  EXPECT_EQ(check_command(c, lim), Reason::kNonFiniteCommand) << "a finite acceleration, a NaN curvature";
  SafetyInputs in;
  in.now_ns = 5;
  in.last_heartbeat_ns = -1;
  EXPECT_EQ(check_planner(in, lim), Reason::kPlannerHeartbeatLost) << "no heartbeat yet";
  in.last_heartbeat_ns = 0;
  EXPECT_EQ(check_planner(in, lim), Reason::kNone);
  in.now_ns = 2'000'000'000;
  EXPECT_EQ(check_planner(in, lim), Reason::kPlannerHeartbeatLost) << "the last one 2 s ago";
}
