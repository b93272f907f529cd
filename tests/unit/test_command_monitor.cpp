#include <gtest/gtest.h>

#include <limits>

#include "vil/actuator/command_monitor.hpp"

using vil::actuator::CommandEnvelope;
using vil::actuator::CommandMonitor;
using vil::actuator::CommandVerdict;
using vil::actuator::MonitorState;

TEST(CommandMonitor, StartsInInitAndBecomesReadyOnAFreshValidCommand) {
  CommandMonitor m(CommandEnvelope{});
  EXPECT_EQ(m.state(), MonitorState::kInit);
  EXPECT_EQ(m.on_command({1.0, 0.01, 0}, 1000), CommandVerdict::kAccepted);
  EXPECT_TRUE(m.update(1000));
  EXPECT_EQ(m.state(), MonitorState::kReady);
}

TEST(CommandMonitor, RejectsNonFiniteOutOfEnvelopeAndStaleCommands) {
  CommandEnvelope env;
  CommandMonitor m(env);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(m.on_command({nan, 0.0, 0}, 0), CommandVerdict::kNotFinite);
  EXPECT_EQ(m.on_command({0.0, std::numeric_limits<double>::infinity(), 0}, 0), CommandVerdict::kNotFinite);
  EXPECT_EQ(m.on_command({env.accel_max_mps2 + 0.1, 0.0, 0}, 0), CommandVerdict::kOutOfEnvelope);
  EXPECT_EQ(m.on_command({env.accel_min_mps2 - 0.1, 0.0, 0}, 0), CommandVerdict::kOutOfEnvelope);
  EXPECT_EQ(m.on_command({0.0, env.curvature_abs_max_1pm + 0.01, 0}, 0), CommandVerdict::kOutOfEnvelope);
  EXPECT_EQ(m.on_command({0.0, 0.0, 0}, env.timeout_ns + 1), CommandVerdict::kStale);
  m.update(env.timeout_ns + 1);
  EXPECT_EQ(m.state(), MonitorState::kInit);
}

TEST(CommandMonitor, ReturnsToInitWhenTheStreamTimesOut) {
  CommandEnvelope env;
  CommandMonitor m(env);
  ASSERT_EQ(m.on_command({0.5, 0.0, 100}, 100), CommandVerdict::kAccepted);
  m.update(100);
  EXPECT_FALSE(m.update(100 + env.timeout_ns));
  EXPECT_TRUE(m.update(101 + env.timeout_ns));
  EXPECT_EQ(m.state(), MonitorState::kInit);
  EXPECT_STREQ(m.reason(), "command timeout");
}
