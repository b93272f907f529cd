// Integration: the DDS transport profiles (runtime.transport / --transport).
// The closed loop around vil-actuator runs over shared memory only and over
// UDPv4 only; a process on shared memory and one on UDP never meet, which
// shows that each profile really restricts what the participant uses.
#include <gtest/gtest.h>
#include <signal.h>

#include <cstdlib>

#include "planner_vehicle_stand_in.hpp"
#include "process_helpers.hpp"

using vil::test::bin;

namespace {

struct Outcome {
  int actuator_exit = -1;
  bool engaged = false;
  std::uint64_t vehicle_states = 0;
  std::string log;
};

// A carried loop delivers more than one second of the 100 Hz vehicle state
// stream in the 5 s run; discovery (above all through a Discovery Server on a
// loaded machine) may take a few of those seconds.
constexpr std::uint64_t kCarriedVehicleStates = 100;

Outcome loop_over(int domain, const std::string& actuator_transport, const std::string& planner_transport) {
  const int port = 29700 + 2 * domain;
  const auto log = vil::test::temp_file("transport_" + actuator_transport + "_" + planner_transport, ".log");
  const auto actuator =
      vil::test::spawn({bin("vil-actuator"), "--domain", std::to_string(domain), "--transport", actuator_transport,
                        "--can-bus", "udp:127.0.0.1:" + std::to_string(port) + ",127.0.0.1:" + std::to_string(port + 1),
                        "--peers", "vil-planner,vil-actuator", "--duration-s", "5"},
                       log);
  Outcome out;
  auto runtime = vil::node::NodeRuntime::create(vil::test::planner_runtime_options(domain, 5.0, planner_transport));
  EXPECT_TRUE(runtime) << runtime.error().message;
  if (runtime) {
    vil::test::PlannerAndVehicle loop(
        *runtime.value(), "udp:127.0.0.1:" + std::to_string(port + 1) + ",127.0.0.1:" + std::to_string(port));
    EXPECT_TRUE(loop.wire());
    (void)runtime.value()->run();
    for (const auto& [t, s] : loop.states) {
      out.engaged = out.engaged || s == vil::msg::ACTUATOR_ENGAGED;
    }
    out.vehicle_states = loop.vehicle_states;
  }
  out.actuator_exit = vil::test::wait_exit(actuator, 20);
  out.log = vil::test::read_file(log);
  return out;
}

}  // namespace

TEST(Transports, SharedMemoryOnlyCarriesTheClosedLoop) {
  const auto r = loop_over(72, "shm", "shm");
  EXPECT_EQ(r.actuator_exit, 0) << r.log;
  EXPECT_TRUE(r.engaged) << r.log;
  EXPECT_GT(r.vehicle_states, kCarriedVehicleStates);
}

TEST(Transports, UdpOnlyCarriesTheClosedLoop) {
  const auto r = loop_over(73, "udp", "udp");
  EXPECT_EQ(r.actuator_exit, 0) << r.log;
  EXPECT_TRUE(r.engaged) << r.log;
  EXPECT_GT(r.vehicle_states, kCarriedVehicleStates);
}

TEST(Transports, SharedMemoryAndUdpOnlyParticipantsNeverMeet) {
  const auto r = loop_over(74, "shm", "udp");
  EXPECT_EQ(r.actuator_exit, vil::node::kExitPeersNeverMatched) << r.log;
  EXPECT_FALSE(r.engaged);
  EXPECT_EQ(r.vehicle_states, 0U);
}

// Discovery Server instead of multicast discovery: with ROS_DISCOVERY_SERVER
// set, every participant is a client of the server (`fastdds discovery`,
// Debian's fastdds-tools); without a server running, nobody meets.
TEST(Transports, DiscoveryServerConnectsClientsAndWithoutItNobodyMeets) {
  ::setenv("ROS_DISCOVERY_SERVER", "127.0.0.1:11911", 1);
  const auto alone = loop_over(75, "udp", "udp");
  EXPECT_EQ(alone.actuator_exit, vil::node::kExitPeersNeverMatched) << alone.log;
  EXPECT_FALSE(alone.engaged);
  const auto server = vil::test::spawn({"/usr/bin/fastdds", "discovery", "-i", "0", "-l", "127.0.0.1", "-p", "11911"},
                                       vil::test::temp_file("discovery_server", ".log"));
  const auto served = loop_over(76, "udp", "udp");
  ::kill(server, SIGINT);
  (void)vil::test::wait_exit(server, 10);
  ::unsetenv("ROS_DISCOVERY_SERVER");
  EXPECT_EQ(served.actuator_exit, 0) << served.log;
  EXPECT_TRUE(served.engaged) << served.log;
  EXPECT_GT(served.vehicle_states, kCarriedVehicleStates);
}
