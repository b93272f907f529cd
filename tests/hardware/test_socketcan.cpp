// Hardware tier: the SocketCAN backend on a real vcan interface (natively
// where the kernel has AF_CAN, else inside the qemu VM of run_tier.sh).
// Every DBC frame through the kernel, filters, kernel receive timestamps,
// the interface taken down and brought back, candump seeing the frames, and
// the real vil-actuator closed around the virtual vehicle for 10 s.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>
#include <thread>
#include <utility>

#include "planner_vehicle_stand_in.hpp"
#include "vil/can/can_bus.hpp"
#include "vil/core/clock.hpp"
#include "vil/node/node_runtime.hpp"
#include "vil_dbc.hpp"

namespace dbc = vil::can::dbc;

namespace {

std::string interface_name() {
  const char* env = std::getenv("VIL_HW_CAN_IF");
  return env != nullptr ? env : "vcan0";
}
std::string uri() {
  return "socketcan:" + interface_name();
}

std::unique_ptr<vil::can::CanBus> open_bus() {
  auto bus = vil::can::open_can_bus(uri());
  EXPECT_TRUE(bus) << bus.error().message;
  return bus ? std::move(bus.value()) : nullptr;
}

std::vector<vil::can::CanFrame> receive_for(vil::can::CanBus& bus, std::size_t want, double timeout_s) {
  std::vector<vil::can::CanFrame> got;
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (got.size() < want && std::chrono::steady_clock::now() < until) {
    bus.receive(got, want - got.size(), 20'000'000);
  }
  return got;
}

// One sample of every message of vehicle.dbc, encoded by the generated codec.
std::vector<vil::can::CanFrame> every_dbc_frame() {
  std::vector<vil::can::CanFrame> frames(dbc::kMessageCount);
  EXPECT_TRUE(dbc::encode(dbc::ActCmd{-1234.5, 0.25, true}, 3, frames[0]).ok());
  EXPECT_TRUE(dbc::encode(dbc::WheelSpeeds{10.1, 10.2, 9.9, 9.8}, 4, frames[1]).ok());
  EXPECT_TRUE(dbc::encode(dbc::VehicleDynamics{13.5, -0.2, -2.5}, 5, frames[2]).ok());
  EXPECT_TRUE(dbc::encode(dbc::SteerDriver{-0.3, 1.5, true, false, 2.0}, 6, frames[3]).ok());
  dbc::PowertrainEnergy energy;
  energy.fuel_flow_gps = 1.25;
  energy.battery_voltage_v = 355.0;
  EXPECT_TRUE(dbc::encode(energy, 7, frames[4]).ok());
  return frames;
}

int sh(const std::string& command) {
  return std::system(command.c_str());
}

}  // namespace

TEST(SocketCan, EveryDbcFrameRoundTripsThroughTheKernel) {
  auto tx = open_bus();
  auto rx = open_bus();
  ASSERT_TRUE(tx && rx);
  const auto frames = every_dbc_frame();
  // Every message of the DBC has its sample here, and nothing else: a new message needs one.
  std::set<std::uint32_t> dbc_ids, sample_ids;
  for (const auto& m : dbc::kMessages) dbc_ids.insert(m.id);
  for (const auto& f : frames) sample_ids.insert(f.id);
  ASSERT_EQ(sample_ids, dbc_ids);
  ASSERT_EQ(frames.size(), dbc_ids.size()) << "one sample per message";
  for (const auto& f : frames) {
    ASSERT_TRUE(tx->send(f).ok());
  }
  const auto got = receive_for(*rx, frames.size(), 2.0);
  ASSERT_EQ(got.size(), frames.size());
  for (std::size_t i = 0; i < frames.size(); ++i) {
    EXPECT_EQ(got[i].id, frames[i].id);
    EXPECT_EQ(got[i].dlc, frames[i].dlc);
    EXPECT_EQ(got[i].data, frames[i].data) << "frame 0x" << std::hex << frames[i].id;
  }
  dbc::ActCmd cmd;
  std::uint8_t counter = 0;
  ASSERT_TRUE(dbc::decode(got[0], cmd, counter).ok());
  EXPECT_NEAR(cmd.wheel_torque_req_nm, -1234.5, 1.0);
  EXPECT_TRUE(cmd.enable);
  EXPECT_EQ(counter, 3);
  EXPECT_EQ(rx->counters().received, frames.size());
  EXPECT_EQ(tx->counters().sent, frames.size());
}

TEST(SocketCan, KernelFiltersDeliverOnlyTheRequestedIds) {
  auto tx = open_bus();
  auto rx = open_bus();
  ASSERT_TRUE(tx && rx);
  ASSERT_TRUE(rx->set_filters({dbc::VehicleDynamics::kId, dbc::PowertrainEnergy::kId}).ok());
  for (const auto& f : every_dbc_frame()) {
    ASSERT_TRUE(tx->send(f).ok());
  }
  const auto got = receive_for(*rx, 5, 1.0);
  ASSERT_EQ(got.size(), 2U);
  EXPECT_EQ(got[0].id, dbc::VehicleDynamics::kId);
  EXPECT_EQ(got[1].id, dbc::PowertrainEnergy::kId);
  ASSERT_TRUE(rx->set_filters({}).ok());  // empty: every id again
  for (const auto& f : every_dbc_frame()) {
    ASSERT_TRUE(tx->send(f).ok());
  }
  EXPECT_EQ(receive_for(*rx, 5, 1.0).size(), 5U);
}

TEST(SocketCan, ReceiveTimestampsAreKernelTimesInOrder) {
  auto tx = open_bus();
  auto rx = open_bus();
  ASSERT_TRUE(tx && rx);
  const vil::core::UtcClock utc;
  const auto before = utc.now_ns();
  for (const auto& f : every_dbc_frame()) {
    ASSERT_TRUE(tx->send(f).ok());
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  const auto got = receive_for(*rx, 5, 1.0);
  const auto after = utc.now_ns();
  ASSERT_EQ(got.size(), 5U);
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_GE(got[i].timestamp_ns, before);  // SO_TIMESTAMPNS: the kernel's wall clock at reception
    EXPECT_LE(got[i].timestamp_ns, after);
    if (i > 0) {
      EXPECT_GT(got[i].timestamp_ns, got[i - 1].timestamp_ns);
    }
  }
}

TEST(SocketCan, InterfaceDownIsDetectedAndTrafficResumesWhenItIsBackUp) {
  auto tx = open_bus();
  auto rx = open_bus();
  ASSERT_TRUE(tx && rx);
  ASSERT_EQ(tx->state(), vil::can::BusState::kUp);
  ASSERT_EQ(sh("ip link set " + interface_name() + " down"), 0);
  EXPECT_EQ(tx->state(), vil::can::BusState::kDown);
  const auto frames = every_dbc_frame();
  EXPECT_FALSE(tx->send(frames[0]).ok());
  EXPECT_EQ(tx->counters().send_failures, 1U);
  ASSERT_EQ(sh("ip link set " + interface_name() + " up"), 0);
  EXPECT_EQ(tx->state(), vil::can::BusState::kUp);
  std::vector<vil::can::CanFrame> stale;
  rx->receive(stale, 64, 0);  // whatever the down interface left behind
  ASSERT_TRUE(tx->send(frames[1]).ok());
  const auto got = receive_for(*rx, 1, 1.0);
  ASSERT_EQ(got.size(), 1U);
  EXPECT_EQ(got[0].id, frames[1].id);
  EXPECT_EQ(rx->state(), vil::can::BusState::kUp);
}

TEST(SocketCan, CandumpSeesEveryFrameTheBackendSends) {
  const std::string log = "/tmp/vil_candump.log";
  const pid_t dump = fork();
  if (dump == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fd, STDOUT_FILENO);
    execlp("candump", "candump", "-L", interface_name().c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  auto tx = open_bus();
  ASSERT_TRUE(tx);
  for (const auto& f : every_dbc_frame()) {
    ASSERT_TRUE(tx->send(f).ok());
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  kill(dump, SIGINT);
  int status = 0;
  waitpid(dump, &status, 0);
  std::ifstream in(log);
  std::set<std::string> seen;
  std::string stamp, ifname, frame;
  while (in >> stamp >> ifname >> frame) {  // "(1734220000.123456) vcan0 100#0102..."
    EXPECT_EQ(ifname, interface_name());
    seen.insert(frame.substr(0, frame.find('#')));
  }
  for (const auto& f : every_dbc_frame()) {
    std::ostringstream id;
    id << std::uppercase << std::hex << f.id;
    const std::string padded = std::string(3 - std::min<std::size_t>(3, id.str().size()), '0') + id.str();
    EXPECT_TRUE(seen.count(padded) == 1) << "candump did not show id " << padded;
  }
}

// The shipped actuator.yaml with its fail-safe timeouts widened for
// software emulation (qemu without KVM runs about ten times slower than
// the host; DESIGN.md); written to /tmp, its path returned.
std::string emulation_config() {
  std::ifstream in(std::string(VIL_DEPLOY_DIR) + "/config/actuator.yaml");
  std::stringstream text;
  text << in.rdbuf();
  std::string yaml = text.str();
  for (const auto& [shipped, widened] :
       {std::pair<std::string, std::string>{"command_timeout_s: 0.2", "command_timeout_s: 0.5"},
        {"heartbeat_timeout_s: 1.5", "heartbeat_timeout_s: 3.0"},
        {"can_rx_timeout_cycles: 5", "can_rx_timeout_cycles: 25"}}) {
    const auto at = yaml.find(shipped);
    EXPECT_NE(at, std::string::npos) << "actuator.yaml has no '" << shipped << "' to widen";
    if (at != std::string::npos) yaml.replace(at, shipped.size(), widened);
  }
  const std::string path = "/tmp/vil_hw_actuator.yaml";
  std::ofstream(path) << yaml;
  return path;
}

TEST(VcanClosedLoop, ActuatorUnitStaysEngagedAndTracksTheCommandedSpeedForTenSeconds) {
  constexpr int kDomain = 68;
  constexpr std::int64_t kEngagedNs = 10'000'000'000;
  const std::string log = "/tmp/vil_hw_actuator.log";
  const std::string config = emulation_config();
  const pid_t actuator = fork();
  if (actuator == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fd, STDOUT_FILENO);
    dup2(fd, STDERR_FILENO);
    const std::string bin = std::string(VIL_BIN_DIR) + "/vil-actuator";
    execl(bin.c_str(), bin.c_str(), "--domain", std::to_string(kDomain).c_str(), "--config", config.c_str(),
          "--can-bus", uri().c_str(), "--peers", "vil-planner,vil-actuator", "--duration-s", "13",
          static_cast<char*>(nullptr));
    _exit(127);
  }
  auto runtime = vil::node::NodeRuntime::create(vil::test::planner_runtime_options(kDomain, 14.0));
  ASSERT_TRUE(runtime) << runtime.error().message;
  vil::test::PlannerAndVehicle loop(*runtime.value(), uri());
  ASSERT_TRUE(loop.wire());
  EXPECT_EQ(runtime.value()->run(), 0);
  int status = 0;
  waitpid(actuator, &status, 0);
  std::ifstream in(log);
  const std::string actuator_log((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << actuator_log;

  // Engaged within the first seconds, and never left ENGAGED for 10 s after that.
  std::int64_t engaged_at = -1;
  for (const auto& [t, s] : loop.states) {
    if (engaged_at < 0 && s == vil::msg::ACTUATOR_ENGAGED) {
      engaged_at = t;
    }
    if (engaged_at >= 0 && t - engaged_at < kEngagedNs) {
      EXPECT_EQ(s, vil::msg::ACTUATOR_ENGAGED) << actuator_log;
    }
  }
  ASSERT_GE(engaged_at, 0) << actuator_log;
  ASSERT_FALSE(loop.states.empty());
  EXPECT_GE(loop.states.back().first - engaged_at, kEngagedNs) << "engaged for less than 10 s";
  // The vehicle followed: up to the commanded speed without overshoot, held there.
  EXPECT_LT(loop.max_speed_mps, vil::test::PlannerAndVehicle::kTargetSpeedMps + 0.5);
  ASSERT_FALSE(loop.speed_after_8s_mps.empty());
  for (double v : loop.speed_after_8s_mps) {
    EXPECT_NEAR(v, vil::test::PlannerAndVehicle::kTargetSpeedMps, 0.5);
  }
  EXPECT_GT(loop.vehicle_counters().commands_accepted, 900U);  // 100 Hz ACT_CMD over 10 s and more
  EXPECT_EQ(loop.vehicle_counters().commands_rejected, 0U);
  EXPECT_GT(loop.vehicle_states, 900U);  // vehicle/state from the actuator unit's CAN decode, 100 Hz
}
