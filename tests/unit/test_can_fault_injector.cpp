// The CAN link injector's faults, checked by the receiving side's own
// decoder and alive-counter check: each fault is seen as what it claims to be.
#include <gtest/gtest.h>

#include "vil/can/can_fault_injector.hpp"
#include "vil_dbc.hpp"

namespace can = vil::can;
namespace dbc = vil::can::dbc;

namespace {

std::vector<can::CanFrame> frames(std::uint8_t counter, double speed_mps = 12.0) {
  can::CanFrame dyn, wheels;
  EXPECT_TRUE(dbc::encode(dbc::VehicleDynamics{speed_mps, 0.01, 0.5}, counter, dyn).ok());
  EXPECT_TRUE(dbc::encode(dbc::WheelSpeeds{12.0, 12.0, 12.0, 12.0}, counter, wheels).ok());
  return {dyn, wheels};
}

}  // namespace

TEST(CanFaultInjector, PassesEverythingUntilAFaultIsSet) {
  can::CanFaultInjector injector;
  auto f = frames(3);
  const auto before = f;
  injector.apply(f, 0);
  ASSERT_EQ(f.size(), 2U);
  EXPECT_EQ(f[0].data, before[0].data);
  EXPECT_EQ(injector.passed(), 2U);
  EXPECT_EQ(injector.altered(), 0U);
}

TEST(CanFaultInjector, SilenceDropsOnlyTheNamedId) {
  can::CanFaultInjector injector;
  injector.set({can::CanFault::kSilence, dbc::VehicleDynamics::kId});
  auto f = frames(0);
  injector.apply(f, 0);
  ASSERT_EQ(f.size(), 1U);
  EXPECT_EQ(f[0].id, dbc::WheelSpeeds::kId);
  injector.set({can::CanFault::kSilence, 0});
  f = frames(1);
  injector.apply(f, 0);
  EXPECT_TRUE(f.empty());
}

TEST(CanFaultInjector, FrozenCounterKeepsAValidChecksumSoOnlyTheCounterCheckFails) {
  can::CanFaultInjector injector;
  injector.set({can::CanFault::kFrozenCounter, dbc::VehicleDynamics::kId});
  can::AliveCounterCheck check;
  int bad_counters = 0;
  for (std::uint8_t k = 5; k < 10; ++k) {
    auto f = frames(k);
    injector.apply(f, 0);
    dbc::VehicleDynamics m;
    std::uint8_t counter = 0;
    ASSERT_TRUE(dbc::decode(f[0], m, counter).ok()) << "checksum must stay valid";
    EXPECT_EQ(counter, 5);
    EXPECT_DOUBLE_EQ(m.vehicle_speed_mps, 12.0);
    bad_counters += check.check(counter) == can::CodecError::kOk ? 0 : 1;
  }
  EXPECT_EQ(bad_counters, 4) << "every frame after the first repeats its counter";
}

TEST(CanFaultInjector, BadChecksumAndWrongLengthAreRejectedByTheDecoder) {
  for (auto [fault, error] : {std::pair{can::CanFault::kBadChecksum, can::CodecError::kBadChecksum},
                              std::pair{can::CanFault::kWrongLength, can::CodecError::kWrongLength}}) {
    can::CanFaultInjector injector;
    injector.set({fault, dbc::VehicleDynamics::kId});
    auto f = frames(2);
    injector.apply(f, 0);
    dbc::VehicleDynamics m;
    std::uint8_t counter = 0;
    EXPECT_EQ(dbc::decode(f[0], m, counter).error, error) << can::to_string(fault);
    EXPECT_TRUE(dbc::decode(f[1], m, counter).error == can::CodecError::kWrongId) << "the other id is untouched";
  }
}

TEST(CanFaultInjector, FaultNamesRoundTrip) {
  for (auto f : {can::CanFault::kNone, can::CanFault::kSilence, can::CanFault::kFrozenCounter,
                 can::CanFault::kBadChecksum, can::CanFault::kWrongLength, can::CanFault::kStuckValues,
                 can::CanFault::kDelay, can::CanFault::kSpacedBadChecksum, can::CanFault::kBadCounterThenSilence}) {
    EXPECT_EQ(can::can_fault_from_string(can::to_string(f)), f);
  }
  EXPECT_FALSE(can::can_fault_from_string("jam").has_value());
}

TEST(CanFaultInjector, StuckValuesHoldEverySignalWhileCounterAndChecksumStayValid) {
  can::CanFaultInjector injector;
  injector.set({can::CanFault::kStuckValues, dbc::VehicleDynamics::kId});
  can::AliveCounterCheck check;
  for (std::uint8_t k = 0; k < 6; ++k) {
    auto f = frames(k, 12.0 + k);
    injector.apply(f, 0);
    dbc::VehicleDynamics m;
    std::uint8_t counter = 0;
    ASSERT_TRUE(dbc::decode(f[0], m, counter).ok()) << "checksum must stay valid";
    EXPECT_EQ(counter, k) << "the counter keeps advancing";
    EXPECT_EQ(check.check(counter), can::CodecError::kOk);
    EXPECT_DOUBLE_EQ(m.vehicle_speed_mps, 12.0) << "the speed sticks at the first altered frame's";
    dbc::WheelSpeeds w;
    ASSERT_TRUE(dbc::decode(f[1], w, counter).ok());
    EXPECT_NEAR(w.wheel_speed_fl_mps, 12.0, 1e-9);
  }
}

TEST(CanFaultInjector, DelayDeliversTheNamedIdLateInOrderAndFlushesAfterTheFaultEnds) {
  can::CanFaultInjector injector;
  constexpr std::int64_t kMs = 1'000'000;
  injector.set({can::CanFault::kDelay, dbc::VehicleDynamics::kId, 30 * kMs});
  std::vector<std::uint8_t> delivered;
  for (std::uint8_t k = 0; k < 10; ++k) {
    auto f = frames(k);
    injector.apply(f, k * 10 * kMs);
    for (const auto& frame : f) {
      if (frame.id != dbc::VehicleDynamics::kId) continue;
      dbc::VehicleDynamics m;
      std::uint8_t counter = 0;
      ASSERT_TRUE(dbc::decode(frame, m, counter).ok());
      EXPECT_GE(k * 10, counter * 10 + 30) << "frame " << int(counter) << " came early";
      delivered.push_back(counter);
    }
  }
  ASSERT_EQ(delivered.size(), 7U) << "frames 0..6 are due by t = 90 ms";
  for (std::size_t i = 0; i < delivered.size(); ++i) EXPECT_EQ(delivered[i], i);
  injector.set({can::CanFault::kNone, 0});
  std::vector<can::CanFrame> none;
  injector.apply(none, 200 * kMs);
  EXPECT_EQ(none.size(), 3U) << "frames still in flight are delivered, not lost";
  EXPECT_EQ(injector.delay_overflows(), 0U);
}

TEST(CanFaultInjector, DelayCountsWhatItCannotHold) {
  can::CanFaultInjector injector;
  injector.set({can::CanFault::kDelay, 0, 1'000'000'000});
  for (int k = 0; k < 200; ++k) {
    auto f = frames(static_cast<std::uint8_t>(k % 16));
    injector.apply(f, k);
    EXPECT_TRUE(f.empty());
  }
  EXPECT_EQ(injector.delay_overflows(), 400U - 256U);
}

TEST(CanFaultInjector, SpacedBadChecksumCorruptsOneFrameInEachInterval) {
  constexpr std::int64_t kMs = 1'000'000;
  can::CanFaultInjector injector;
  injector.set({can::CanFault::kSpacedBadChecksum, dbc::VehicleDynamics::kId, 1'500 * kMs});
  std::vector<std::int64_t> corrupted_ms;
  for (std::int64_t t = 0; t < 5'000; t += 10) {
    auto f = frames(static_cast<std::uint8_t>((t / 10) & 0x0F));
    injector.apply(f, t * kMs);
    dbc::VehicleDynamics m;
    std::uint8_t counter = 0;
    if (dbc::decode(f[0], m, counter).error == can::CodecError::kBadChecksum) corrupted_ms.push_back(t);
  }
  EXPECT_EQ(corrupted_ms, (std::vector<std::int64_t>{0, 1'500, 3'000, 4'500}));
}

TEST(CanFaultInjector, BadCounterThenSilenceJumpsOneCounterAndDropsTheRest) {
  can::CanFaultInjector injector;
  injector.set({can::CanFault::kBadCounterThenSilence, dbc::VehicleDynamics::kId});
  can::AliveCounterCheck check;
  auto f = frames(3);
  ASSERT_EQ(check.check(3), can::CodecError::kOk);
  f = frames(4);
  injector.apply(f, 0);
  ASSERT_EQ(f.size(), 2U);
  dbc::VehicleDynamics m;
  std::uint8_t counter = 0;
  ASSERT_TRUE(dbc::decode(f[0], m, counter).ok()) << "checksum must stay valid";
  EXPECT_NE(check.check(counter), can::CodecError::kOk) << "counter " << int(counter);
  for (std::uint8_t k = 5; k < 9; ++k) {
    f = frames(k);
    injector.apply(f, 0);
    ASSERT_EQ(f.size(), 1U);
    EXPECT_EQ(f[0].id, dbc::WheelSpeeds::kId) << "the named id falls silent, the other passes";
  }
}
