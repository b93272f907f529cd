#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <string>

#include "vil/safety/fail_safe.hpp"

using namespace vil::safety;

namespace {

constexpr std::int64_t kMs = 1'000'000;

// Drives a FailSafe with healthy streams and lets a test inject one trigger.
class Harness {
 public:
  Harness() : fs_(SafetyLimits{}) {}

  SafetyInputs healthy() {
    now_ += 10 * kMs;
    stamp_ += 10 * kMs;
    SafetyInputs in;
    in.now_ns = now_;
    in.command = CommandSample{0.5, 0.0, stamp_};
    in.last_command_ns = now_;
    in.last_heartbeat_ns = now_ - 100 * kMs;
    in.last_vehicle_frame_ns = now_ - 5 * kMs;
    in.vehicle_speed_mps = 0.0;
    return in;
  }
  SafetyState step(const SafetyInputs& in) {
    if (in.command && std::isfinite(in.command->accel_mps2) && std::fabs(in.command->accel_mps2) <= 4.0 &&
        in.command->source_stamp_ns > accepted_stamp_ && in.now_ns - in.command->source_stamp_ns <= 300 * kMs) {
      accepted_stamp_ = in.command->source_stamp_ns;
    }
    return fs_.step(in).state;
  }
  SafetyState state() const { return fs_.status().state; }
  std::int64_t accepted_stamp() const { return accepted_stamp_; }
  FailSafe& machine() { return fs_; }

  void reach(SafetyState target) {
    step(healthy());  // -> READY
    if (target == SafetyState::kInit) {
      auto lost = healthy();  // a fault in READY returns to INIT, after a command was seen
      lost.last_heartbeat_ns = lost.now_ns - 5'000 * kMs;
      step(lost);
      return;
    }
    if (target == SafetyState::kReady) return;
    auto engage = healthy();
    engage.engage_request = true;
    step(engage);  // -> ENGAGED
    if (target == SafetyState::kEngaged) return;
    auto in = healthy();
    if (target == SafetyState::kDegraded) in.can_bad_counter = true;
    if (target == SafetyState::kFailsafe) in.last_heartbeat_ns = in.now_ns - 5'000 * kMs;
    if (target == SafetyState::kManual) in.brake_pedal = true;
    step(in);
  }

 private:
  FailSafe fs_;
  std::int64_t now_ = 1'000 * kMs;
  std::int64_t stamp_ = 1'000 * kMs;
  std::int64_t accepted_stamp_ = -1;
};

enum class Trigger {
  kHealthy,
  kCommandTimeout,
  kDeadlineMissed,
  kHeartbeatLost,
  kStale,
  kNonMonotonic,
  kNonFinite,
  kOutOfEnvelope,
  kCanTimeout,
  kCanBadCounter,
  kCanBadChecksum,
  kActuatorFault,
  kDriverBrake,
  kEngage,
  kReset,
};
const Trigger kAllTriggers[] = {Trigger::kHealthy,       Trigger::kCommandTimeout, Trigger::kDeadlineMissed,
                                Trigger::kHeartbeatLost, Trigger::kStale,          Trigger::kNonMonotonic,
                                Trigger::kNonFinite,     Trigger::kOutOfEnvelope,  Trigger::kCanTimeout,
                                Trigger::kCanBadCounter, Trigger::kCanBadChecksum, Trigger::kActuatorFault,
                                Trigger::kDriverBrake,   Trigger::kEngage,         Trigger::kReset};

SafetyInputs with_trigger(Harness& h, Trigger t) {
  const std::int64_t previous_stamp = h.accepted_stamp();
  auto in = h.healthy();
  switch (t) {
    case Trigger::kHealthy: break;
    case Trigger::kCommandTimeout:
      in.command.reset();
      in.last_command_ns = in.now_ns - 300 * kMs;
      break;
    case Trigger::kDeadlineMissed: in.dds_deadline_missed = true; break;
    case Trigger::kHeartbeatLost: in.last_heartbeat_ns = in.now_ns - 2'000 * kMs; break;
    case Trigger::kStale: in.command->source_stamp_ns = in.now_ns - 400 * kMs; break;
    case Trigger::kNonMonotonic: in.command->source_stamp_ns = previous_stamp; break;
    case Trigger::kNonFinite: in.command->accel_mps2 = std::numeric_limits<double>::quiet_NaN(); break;
    case Trigger::kOutOfEnvelope: in.command->accel_mps2 = 10.0; break;
    case Trigger::kCanTimeout: in.last_vehicle_frame_ns = in.now_ns - 100 * kMs; break;
    case Trigger::kCanBadCounter: in.can_bad_counter = true; break;
    case Trigger::kCanBadChecksum: in.can_bad_checksum = true; break;
    case Trigger::kActuatorFault: in.vehicle_actuator_fault = true; break;
    case Trigger::kDriverBrake: in.brake_pedal = true; break;
    case Trigger::kEngage: in.engage_request = true; break;
    case Trigger::kReset: in.reset_request = true; break;
  }
  return in;
}

bool is_fault_trigger(Trigger t) {
  return t != Trigger::kHealthy && t != Trigger::kDriverBrake && t != Trigger::kEngage && t != Trigger::kReset;
}

SafetyState expected(SafetyState from, Trigger t) {
  const bool fault = is_fault_trigger(t);
  const bool frame_error = t == Trigger::kCanBadCounter || t == Trigger::kCanBadChecksum;
  switch (from) {
    case SafetyState::kInit: return fault ? SafetyState::kInit : SafetyState::kReady;
    case SafetyState::kReady:
      if (fault) return SafetyState::kInit;
      return t == Trigger::kEngage ? SafetyState::kEngaged : SafetyState::kReady;
    case SafetyState::kEngaged:
      if (t == Trigger::kDriverBrake) return SafetyState::kManual;
      if (frame_error) return SafetyState::kDegraded;
      return fault ? SafetyState::kFailsafe : SafetyState::kEngaged;
    case SafetyState::kDegraded:
      if (t == Trigger::kDriverBrake) return SafetyState::kManual;
      return fault ? SafetyState::kFailsafe : SafetyState::kDegraded;
    case SafetyState::kFailsafe: return t == Trigger::kReset ? SafetyState::kInit : SafetyState::kFailsafe;
    case SafetyState::kManual: return t == Trigger::kReset ? SafetyState::kInit : SafetyState::kManual;
  }
  return from;
}

}  // namespace

TEST(FailSafe, EveryTriggerInEveryStateLeadsToTheExpectedState) {
  const SafetyState states[] = {SafetyState::kInit,     SafetyState::kReady,    SafetyState::kEngaged,
                                SafetyState::kDegraded, SafetyState::kFailsafe, SafetyState::kManual};
  int cases = 0;
  for (const auto from : states) {
    for (const auto t : kAllTriggers) {
      Harness h;
      h.reach(from);
      ASSERT_EQ(h.state(), from) << "setup";
      const auto next = h.step(with_trigger(h, t));
      EXPECT_EQ(next, expected(from, t)) << "from " << to_string(from) << " trigger " << static_cast<int>(t);
      ++cases;
    }
  }
  EXPECT_EQ(cases, 6 * 15);
}

TEST(FailSafe, EachFaultIsReportedWithItsOwnReason) {
  const std::map<Trigger, Reason> reasons = {
      {Trigger::kCommandTimeout, Reason::kCommandTimeout},      {Trigger::kDeadlineMissed, Reason::kDeadlineMissed},
      {Trigger::kHeartbeatLost, Reason::kPlannerHeartbeatLost}, {Trigger::kStale, Reason::kStaleTimestamp},
      {Trigger::kNonMonotonic, Reason::kNonMonotonicTimestamp}, {Trigger::kNonFinite, Reason::kNonFiniteCommand},
      {Trigger::kOutOfEnvelope, Reason::kCommandOutOfEnvelope}, {Trigger::kCanTimeout, Reason::kCanReceiveTimeout},
      {Trigger::kActuatorFault, Reason::kVehicleActuatorFault}};
  for (const auto& [trigger, reason] : reasons) {
    Harness h;
    h.reach(SafetyState::kEngaged);
    h.step(with_trigger(h, trigger));
    EXPECT_EQ(h.machine().status().state, SafetyState::kFailsafe) << to_string(reason);
    EXPECT_EQ(h.machine().status().reason, reason) << to_string(h.machine().status().reason);
    EXPECT_TRUE(is_fault(reason));
  }
}

TEST(FailSafe, FaultsLatchUntilAResetAtStandstill) {
  Harness h;
  h.reach(SafetyState::kFailsafe);
  for (int i = 0; i < 50; ++i) EXPECT_EQ(h.step(h.healthy()), SafetyState::kFailsafe);
  auto moving_reset = h.healthy();
  moving_reset.reset_request = true;
  moving_reset.vehicle_speed_mps = 3.0;
  EXPECT_EQ(h.step(moving_reset), SafetyState::kFailsafe);
  auto reset = h.healthy();
  reset.reset_request = true;
  EXPECT_EQ(h.step(reset), SafetyState::kInit);
  EXPECT_FALSE(h.machine().has_authority());
}

TEST(FailSafe, SecondCorruptFrameWithinTheWindowIsAFailsafeAndQuietWindowRecovers) {
  Harness h;
  h.reach(SafetyState::kDegraded);
  EXPECT_TRUE(h.machine().has_authority());
  auto again = h.healthy();
  again.can_bad_checksum = true;
  EXPECT_EQ(h.step(again), SafetyState::kFailsafe);

  Harness quiet;
  quiet.reach(SafetyState::kDegraded);
  for (int i = 0; i < 101; ++i) quiet.step(quiet.healthy());
  EXPECT_EQ(quiet.state(), SafetyState::kEngaged);
}

TEST(FailSafe, EngageIsRefusedWhileTheBrakeIsPressed) {
  Harness h;
  h.reach(SafetyState::kReady);
  auto in = h.healthy();
  in.engage_request = true;
  in.brake_pedal = true;
  EXPECT_EQ(h.step(in), SafetyState::kReady);
}

TEST(FailSafe, VehicleAndWheelSpeedsApartForTheWindowIsAFailsafeThatDistrustsTheFeedback) {
  Harness h;
  h.reach(SafetyState::kEngaged);
  auto apart = [&](double vehicle_mps, double wheels_mps) {
    auto in = h.healthy();
    in.vehicle_speed_mps = vehicle_mps;
    in.wheel_speed_mean_mps = wheels_mps;
    return h.step(in);
  };
  // 15 % of 20 m/s is 3 m/s: 2.5 m/s apart at speed is within the bound.
  for (int i = 0; i < 30; ++i) EXPECT_EQ(apart(20.0, 17.5), SafetyState::kEngaged);
  // 1.5 m/s apart at 8 m/s: tolerated for 100 ms (10 steps of 10 ms), then a fault.
  for (int i = 0; i < 10; ++i) EXPECT_EQ(apart(8.0, 6.5), SafetyState::kEngaged) << "step " << i;
  EXPECT_TRUE(h.machine().feedback_trusted());
  EXPECT_EQ(apart(8.0, 6.5), SafetyState::kFailsafe);
  EXPECT_EQ(h.machine().status().reason, Reason::kSpeedImplausible);
  EXPECT_TRUE(is_fault(Reason::kSpeedImplausible));
  EXPECT_FALSE(h.machine().feedback_trusted());
  auto reset = h.healthy();
  reset.reset_request = true;
  EXPECT_EQ(h.step(reset), SafetyState::kInit);
  EXPECT_TRUE(h.machine().feedback_trusted()) << "the operator's reset restores trust";
}

TEST(FailSafe, OnlySensorSideFaultsWithdrawTrustInTheFeedback) {
  for (const auto& [trigger, trusted] :
       {std::pair{Trigger::kCanTimeout, false}, std::pair{Trigger::kCanBadChecksum, false},
        std::pair{Trigger::kHeartbeatLost, true}, std::pair{Trigger::kNonFinite, true},
        std::pair{Trigger::kActuatorFault, true}}) {
    Harness h;
    h.reach(SafetyState::kDegraded);  // a second corrupt frame is then a FAILSAFE
    h.step(with_trigger(h, trigger));
    ASSERT_EQ(h.state(), SafetyState::kFailsafe) << static_cast<int>(trigger);
    EXPECT_EQ(h.machine().feedback_trusted(), trusted) << to_string(h.machine().status().reason);
  }
}

TEST(FailSafe, ABriefSpeedDisagreementResetsItsWindow) {
  Harness h;
  h.reach(SafetyState::kEngaged);
  for (int round = 0; round < 5; ++round) {
    for (int i = 0; i < 8; ++i) {
      auto in = h.healthy();
      in.vehicle_speed_mps = 8.0;
      in.wheel_speed_mean_mps = 5.0;
      EXPECT_EQ(h.step(in), SafetyState::kEngaged);
    }
    auto agree = h.healthy();
    agree.vehicle_speed_mps = 8.0;
    agree.wheel_speed_mean_mps = 8.0;
    EXPECT_EQ(h.step(agree), SafetyState::kEngaged);
  }
}

TEST(MinimalRiskManeuver, StopsWithinTheDecelerationAndJerkBoundsThenHolds) {
  const StopProfileLimits lim;
  for (double a0 : {1.5, 0.0, -2.0}) {
    for (double v0 : {2.0, 8.0, 13.9}) {
      MinimalRiskManeuver mrm(lim);
      mrm.start(a0);
      double v = v0, a_prev = a0;
      const double dt = 0.01;
      double t = 0.0;
      for (; t < 30.0 && v > 0.0; t += dt) {
        const double a = mrm.step(dt, v);
        EXPECT_GE(a, -lim.decel_mps2 - 1e-9) << "v0 " << v0 << " a0 " << a0;
        EXPECT_LE(std::fabs(a - a_prev) / dt, lim.jerk_mps3 + 1e-6) << "v0 " << v0 << " a0 " << a0 << " t " << t;
        a_prev = a;
        v = std::max(0.0, v + a * dt);
      }
      EXPECT_EQ(v, 0.0) << "did not stop: v0 " << v0;
      EXPECT_LT(t, v0 / 1.0 + 5.0);
      for (int i = 0; i < 300; ++i) a_prev = mrm.step(dt, 0.0);
      EXPECT_NEAR(a_prev, -lim.hold_decel_mps2, 1e-9) << "standstill hold";
    }
  }
}

// A stop that starts from cruising, its sensors' last trusted speed given.
MinimalRiskManeuver open_loop_stop(const StopProfileLimits& lim, double last_trusted_speed_mps) {
  MinimalRiskManeuver mrm(lim);
  mrm.track(last_trusted_speed_mps);
  mrm.start(0.0);
  return mrm;
}

TEST(MinimalRiskManeuver, WithoutTrustedSensorsStopsOnItsOwnSpeedEstimate) {
  const StopProfileLimits lim;
  MinimalRiskManeuver mrm = open_loop_stop(lim, 12.0);
  const double dt = 0.01;
  double a_prev = 0.0, t = 0.0;
  for (; t < 30.0 && mrm.speed_estimate_mps() > 0.0; t += dt) {
    const double a = mrm.step_open_loop(dt);
    EXPECT_GE(a, -lim.decel_mps2 - 1e-9);
    EXPECT_LE(std::fabs(a - a_prev) / dt, lim.jerk_mps3 + 1e-6) << "t " << t;
    a_prev = a;
  }
  EXPECT_EQ(mrm.speed_estimate_mps(), 0.0);
  // 12 m/s at 3 m/s^2 is 4 s, plus the jerk-limited ramps in and out.
  EXPECT_GT(t, 4.0);
  EXPECT_LT(t, 6.0);
  for (int k = 0; k < 200; ++k) a_prev = mrm.step_open_loop(dt);
  EXPECT_NEAR(a_prev, -lim.decel_mps2, 1e-9) << "holds at the stop's deceleration: its standstill is an estimate";
}

// The drill can_stuck_vehicle_speed: the speed stuck at 10 m/s while the drive took the car to 14 m/s.
TEST(MinimalRiskManeuver, WithoutTrustedSensorsALowLastSpeedStillStopsTheVehicleAtTheStopsDeceleration) {
  const StopProfileLimits lim;
  MinimalRiskManeuver mrm = open_loop_stop(lim, 10.0);
  const double dt = 0.01;
  double true_speed_mps = 14.0, t = 0.0;
  for (; t < 30.0 && true_speed_mps > 0.0; t += dt) {
    true_speed_mps = std::max(0.0, true_speed_mps + mrm.step_open_loop(dt) * dt);
  }
  EXPECT_EQ(true_speed_mps, 0.0);
  // 14 m/s at 3 m/s^2 is 4.7 s, plus the jerk-limited ramp in (0.6 s); at the standstill hold's
  // 1 m/s^2 once the estimate reached zero (after 3.9 s) it took over 8 s.
  EXPECT_LT(t, 14.0 / lim.decel_mps2 + lim.decel_mps2 / lim.jerk_mps3 + 0.1);
}
