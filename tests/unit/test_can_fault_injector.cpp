// The CAN link injector's faults, checked by the receiving side's own
// decoder and alive-counter check: each fault is seen as what it claims to be.
#include <gtest/gtest.h>

#include "vil/can/can_fault_injector.hpp"
#include "vil_dbc.hpp"

namespace can = vil::can;
namespace dbc = vil::can::dbc;

namespace {

std::vector<can::CanFrame> frames(std::uint8_t counter) {
  can::CanFrame dyn, wheels;
  EXPECT_TRUE(dbc::encode(dbc::VehicleDynamics{12.0, 0.01, 0.5}, counter, dyn).ok());
  EXPECT_TRUE(dbc::encode(dbc::WheelSpeeds{12.0, 12.0, 12.0, 12.0}, counter, wheels).ok());
  return {dyn, wheels};
}

}  // namespace

TEST(CanFaultInjector, PassesEverythingUntilAFaultIsSet) {
  can::CanFaultInjector injector;
  auto f = frames(3);
  const auto before = f;
  injector.apply(f);
  ASSERT_EQ(f.size(), 2U);
  EXPECT_EQ(f[0].data, before[0].data);
  EXPECT_EQ(injector.passed(), 2U);
  EXPECT_EQ(injector.altered(), 0U);
}

TEST(CanFaultInjector, SilenceDropsOnlyTheNamedId) {
  can::CanFaultInjector injector;
  injector.set({can::CanFault::kSilence, dbc::VehicleDynamics::kId});
  auto f = frames(0);
  injector.apply(f);
  ASSERT_EQ(f.size(), 1U);
  EXPECT_EQ(f[0].id, dbc::WheelSpeeds::kId);
  injector.set({can::CanFault::kSilence, 0});
  f = frames(1);
  injector.apply(f);
  EXPECT_TRUE(f.empty());
}

TEST(CanFaultInjector, FrozenCounterKeepsAValidChecksumSoOnlyTheCounterCheckFails) {
  can::CanFaultInjector injector;
  injector.set({can::CanFault::kFrozenCounter, dbc::VehicleDynamics::kId});
  can::AliveCounterCheck check;
  int bad_counters = 0;
  for (std::uint8_t k = 5; k < 10; ++k) {
    auto f = frames(k);
    injector.apply(f);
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
    injector.apply(f);
    dbc::VehicleDynamics m;
    std::uint8_t counter = 0;
    EXPECT_EQ(dbc::decode(f[0], m, counter).error, error) << can::to_string(fault);
    EXPECT_TRUE(dbc::decode(f[1], m, counter).error == can::CodecError::kWrongId) << "the other id is untouched";
  }
}

TEST(CanFaultInjector, FaultNamesRoundTrip) {
  for (auto f : {can::CanFault::kNone, can::CanFault::kSilence, can::CanFault::kFrozenCounter,
                 can::CanFault::kBadChecksum, can::CanFault::kWrongLength}) {
    EXPECT_EQ(can::can_fault_from_string(can::to_string(f)), f);
  }
  EXPECT_FALSE(can::can_fault_from_string("jam").has_value());
}
