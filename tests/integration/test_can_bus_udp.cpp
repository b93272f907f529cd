// The CAN bus interface over its UDP (cannelloni) backend on loopback; the
// SocketCAN backend's vcan tests belong to the hardware tier.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include "vil/can/can_bus.hpp"
#include "vil_dbc.hpp"

using namespace vil::can;

namespace {
std::string ports(int a, int b) {
  return "udp:127.0.0.1:" + std::to_string(a) + ",127.0.0.1:" + std::to_string(b);
}
const int kBase = 23000 + static_cast<int>(getpid() % 1000) * 4;
}  // namespace

TEST(CanBusUdp, EveryDbcFrameTravelsBetweenTwoEnds) {
  auto actuator = open_can_bus(ports(kBase, kBase + 1));
  auto vehicle = open_can_bus(ports(kBase + 1, kBase));
  ASSERT_TRUE(actuator.ok()) << actuator.error().message;
  ASSERT_TRUE(vehicle.ok()) << vehicle.error().message;
  CanFrame f;
  ASSERT_TRUE(dbc::encode(dbc::ActCmd{250.0, 0.05, true}, 3, f).ok());
  ASSERT_TRUE(actuator.value()->send(f).ok());
  ASSERT_TRUE(dbc::encode(dbc::VehicleDynamics{12.0, 0.1, -0.5}, 7, f).ok());
  ASSERT_TRUE(vehicle.value()->send(f).ok());
  std::vector<CanFrame> got;
  for (int i = 0; i < 50 && got.empty(); ++i) vehicle.value()->receive(got, 8, 20'000'000);
  ASSERT_EQ(got.size(), 1u);
  dbc::ActCmd cmd;
  std::uint8_t counter = 0;
  ASSERT_TRUE(dbc::decode(got[0], cmd, counter).ok());
  EXPECT_NEAR(cmd.wheel_torque_req_nm, 250.0, 0.25);
  EXPECT_EQ(counter, 3);
  got.clear();
  for (int i = 0; i < 50 && got.empty(); ++i) actuator.value()->receive(got, 8, 20'000'000);
  ASSERT_EQ(got.size(), 1u);
  dbc::VehicleDynamics vd;
  ASSERT_TRUE(dbc::decode(got[0], vd, counter).ok());
  EXPECT_NEAR(vd.vehicle_speed_mps, 12.0, 0.005);
}

TEST(CanBusUdp, FiltersDropOtherIdsAndMalformedPacketsAreCounted) {
  auto rx = open_can_bus(ports(kBase + 2, kBase + 3));
  auto tx = open_can_bus(ports(kBase + 3, kBase + 2));
  ASSERT_TRUE(rx.ok() && tx.ok());
  ASSERT_TRUE(rx.value()->set_filters({dbc::ActCmd::kId}).ok());
  CanFrame other;
  other.id = 0x555;
  other.dlc = 1;
  ASSERT_TRUE(tx.value()->send(other).ok());
  // A stray datagram that is not cannelloni.
  const int raw = ::socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(static_cast<std::uint16_t>(kBase + 2));
  inet_pton(AF_INET, "127.0.0.1", &to.sin_addr);
  const char junk[] = "hello";
  ::sendto(raw, junk, sizeof junk, 0, reinterpret_cast<const sockaddr*>(&to), sizeof to);
  ::close(raw);
  CanFrame wanted;
  ASSERT_TRUE(dbc::encode(dbc::ActCmd{0.0, 0.0, false}, 0, wanted).ok());
  ASSERT_TRUE(tx.value()->send(wanted).ok());
  std::vector<CanFrame> got;
  for (int i = 0; i < 50 && got.empty(); ++i) rx.value()->receive(got, 8, 20'000'000);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].id, dbc::ActCmd::kId);
  for (int i = 0; i < 10 && rx.value()->counters().dropped_malformed == 0; ++i) rx.value()->receive(got, 8, 10'000'000);
  EXPECT_EQ(rx.value()->counters().dropped_malformed, 1u);
}

TEST(CanBusUri, BadUrisAndMissingInterfacesAreClearErrors) {
  auto bad = open_can_bus("serial:/dev/ttyS0");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("unknown CAN bus URI 'serial:/dev/ttyS0'"), std::string::npos);
  auto half = open_can_bus("udp:127.0.0.1:20000");
  ASSERT_FALSE(half.ok());
  EXPECT_NE(half.error().message.find("expected udp:"), std::string::npos);
  auto missing = open_can_bus("socketcan:vilnone0");
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.error().message.find("socketcan:vilnone0"), std::string::npos) << missing.error().message;
}
