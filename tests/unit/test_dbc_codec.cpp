#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>

#include "vil_dbc.hpp"

using namespace vil::can;
using namespace vil::can::dbc;

namespace {
bool is_framing(const SignalSpec& s) {
  return std::strcmp(s.name, "Counter") == 0 || std::strcmp(s.name, "Checksum") == 0;
}
}  // namespace

TEST(DbcCodec, EveryMessageHasCounterAndChecksumAndKnownCycleTime) {
  ASSERT_EQ(kMessageCount, 5);
  for (int m = 0; m < kMessageCount; ++m) {
    int framing = 0;
    for (int i = 0; i < kMessages[m].signal_count; ++i) framing += is_framing(kMessages[m].signals[i]) ? 1 : 0;
    EXPECT_EQ(framing, 2) << kMessages[m].name;
    EXPECT_GT(kMessages[m].cycle_time_ms, 0) << kMessages[m].name;
  }
}

TEST(DbcCodec, EverySignalRoundTripsMinimumMaximumZeroAndSign) {
  for (int m = 0; m < kMessageCount; ++m) {
    for (int i = 0; i < kMessages[m].signal_count; ++i) {
      const SignalSpec& s = kMessages[m].signals[i];
      SCOPED_TRACE(std::string(kMessages[m].name) + "." + s.name);
      for (double v :
           {s.minimum, s.maximum, 0.0, s.minimum + s.factor, s.maximum - s.factor, 0.5 * (s.minimum + s.maximum)}) {
        if (v < s.minimum || v > s.maximum) continue;
        CanFrame f;
        f.dlc = 8;
        ASSERT_TRUE(pack_signal(s, v, f).ok()) << v;
        EXPECT_NEAR(unpack_signal(s, f), v, 0.5 * s.factor + 1e-9) << v;
      }
      if (s.is_signed) {
        CanFrame f;
        ASSERT_TRUE(pack_signal(s, -10.0 * s.factor, f).ok());
        EXPECT_LT(unpack_signal(s, f), 0.0);
      }
    }
  }
}

TEST(DbcCodec, OutOfRangeAndNonFiniteValuesAreRejectedNamingTheSignal) {
  for (int m = 0; m < kMessageCount; ++m) {
    for (int i = 0; i < kMessages[m].signal_count; ++i) {
      const SignalSpec& s = kMessages[m].signals[i];
      CanFrame f;
      auto above = pack_signal(s, s.maximum + s.factor, f);
      EXPECT_EQ(above.error, CodecError::kOutOfRange) << s.name;
      EXPECT_STREQ(above.signal, s.name);
      EXPECT_EQ(pack_signal(s, s.minimum - s.factor, f).error, CodecError::kOutOfRange) << s.name;
      EXPECT_EQ(pack_signal(s, std::nan(""), f).error, CodecError::kNotFinite) << s.name;
    }
  }
}

TEST(DbcCodec, ActuatorCommandMatchesAFrameComputedByHandFromTheDbc) {
  // WheelTorqueReq 100 Nm -> raw 200 (0x00C8); SteerAngleReq 0.1 rad -> raw 1000 (0x03E8);
  // Enable 1; Counter 5; checksum 0xFF ^ ((0xC8+0xE8+0x03+0x01+0x05 + 0x00 + 0x01) & 0xFF) = 0x45.
  CanFrame f;
  ASSERT_TRUE(encode(ActCmd{100.0, 0.1, true}, 5, f).ok());
  const std::uint8_t expected[8] = {0xC8, 0x00, 0xE8, 0x03, 0x01, 0x00, 0x05, 0x45};
  EXPECT_EQ(f.id, 256u);
  EXPECT_EQ(f.dlc, 8);
  for (int i = 0; i < 8; ++i) EXPECT_EQ(f.data[static_cast<std::size_t>(i)], expected[i]) << "byte " << i;
}

TEST(DbcCodec, TypedMessagesRoundTrip) {
  CanFrame f;
  std::uint8_t counter = 0;
  ASSERT_TRUE(encode(ActCmd{-2500.5, -0.2345, true}, 9, f).ok());
  ActCmd cmd;
  ASSERT_TRUE(decode(f, cmd, counter).ok());
  EXPECT_NEAR(cmd.wheel_torque_req_nm, -2500.5, 0.25);
  EXPECT_NEAR(cmd.steer_angle_req_rad, -0.2345, 5e-5);
  EXPECT_TRUE(cmd.enable);
  EXPECT_EQ(counter, 9);

  ASSERT_TRUE(encode(WheelSpeeds{10.0, 10.01, 9.99, 40.95}, 1, f).ok());
  WheelSpeeds ws;
  ASSERT_TRUE(decode(f, ws, counter).ok());
  EXPECT_NEAR(ws.wheel_speed_rr_mps, 40.95, 0.005);
  EXPECT_NEAR(ws.wheel_speed_fr_mps, 10.01, 0.005);

  ASSERT_TRUE(encode(VehicleDynamics{13.9, -0.25, -3.5}, 2, f).ok());
  VehicleDynamics vd;
  ASSERT_TRUE(decode(f, vd, counter).ok());
  EXPECT_NEAR(vd.yaw_rate_radps, -0.25, 5e-5);
  EXPECT_NEAR(vd.accel_long_mps2, -3.5, 0.005);

  ASSERT_TRUE(encode(SteerDriver{-1.5, 2.5, true, false, -3.2}, 3, f).ok());
  SteerDriver sd;
  ASSERT_TRUE(decode(f, sd, counter).ok());
  EXPECT_TRUE(sd.brake_pedal);
  EXPECT_FALSE(sd.actuator_fault);
  EXPECT_NEAR(sd.driver_steer_torque_nm, -3.2, 0.005);

  ASSERT_TRUE(encode(PowertrainEnergy{1.234, 360.5, -120.25}, 4, f).ok());
  PowertrainEnergy pe;
  ASSERT_TRUE(decode(f, pe, counter).ok());
  EXPECT_NEAR(pe.fuel_flow_gps, 1.234, 5e-4);
  EXPECT_NEAR(pe.battery_current_a, -120.25, 0.005);
}

TEST(DbcCodec, DecodeRejectsWrongIdWrongLengthAndBadChecksum) {
  CanFrame f;
  ASSERT_TRUE(encode(ActCmd{100.0, 0.1, true}, 5, f).ok());
  ActCmd cmd;
  std::uint8_t counter = 0;
  CanFrame wrong_id = f;
  wrong_id.id = 257;
  EXPECT_EQ(decode(wrong_id, cmd, counter).error, CodecError::kWrongId);
  CanFrame short_frame = f;
  short_frame.dlc = 7;
  EXPECT_EQ(decode(short_frame, cmd, counter).error, CodecError::kWrongLength);
  for (std::size_t byte = 0; byte < 8; ++byte) {
    CanFrame corrupt = f;
    corrupt.data[byte] = static_cast<std::uint8_t>(corrupt.data[byte] ^ 0x10);
    EXPECT_EQ(decode(corrupt, cmd, counter).error, CodecError::kBadChecksum) << "byte " << byte;
  }
}

TEST(DbcCodec, AliveCounterMustAdvanceByOneAndWraps) {
  AliveCounterCheck c;
  for (std::uint8_t k : std::initializer_list<std::uint8_t>{14, 15, 0, 1})
    EXPECT_EQ(c.check(k), CodecError::kOk) << int(k);
  EXPECT_EQ(c.check(3), CodecError::kBadCounter);  // skipped 2
  EXPECT_EQ(c.check(4), CodecError::kOk);
  EXPECT_EQ(c.check(4), CodecError::kBadCounter);  // stuck
}
