// Integration: a man in the middle on the UDP path between two computers
// (tests/mitm/mitm_netns.sh): vil-planner on one; vil-twin, vil-actuator and
// vil-recorder on the other; and on the bridge between them
// vil-test-rtps-tamper, which from a moment on inverts one byte of every
// RTPS data submessage it forwards. Under DDS Security nothing it changed is
// delivered: the actuator unit fails safe as on the loss of the command
// stream, and the recorder records none of the planner's commands after the
// change began. Without it the changed commands are delivered.
#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "process_helpers.hpp"

namespace {

const std::string kScript = std::string(VIL_SOURCE_DIR) + "/tests/mitm/mitm_netns.sh";
constexpr std::int64_t kInFlightNs = 20'000'000;  // samples on the wire when the change began

struct Outcome {
  std::string failsafe_reason;  // "" when the unit never failed safe
  double detection_s = -1.0;    // change -> FAILSAFE in the unit's log
  int commands_after = 0;       // control/command samples recorded after the change began
  int changed_commands_after = 0;
  std::string relay_log, actuator_log;
};

std::int64_t steady_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

class Mitm : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto up = vil::test::run_command(kScript + " up", 30);
    ASSERT_EQ(up.exit_code, 0) << up.output;
  }
  void TearDown() override {
    for (const pid_t pid : children_) ::kill(pid, SIGTERM);
    for (const pid_t pid : children_) {
      if (vil::test::wait_exit(pid, 5) < 0) ::kill(pid, SIGKILL);
    }
    (void)vil::test::run_command(kScript + " down", 30);
  }

  pid_t start(const std::string& ns, std::vector<std::string> argv, const std::string& log) {
    argv.insert(argv.begin(), {"/usr/sbin/ip", "netns", "exec", ns});
    const pid_t pid = vil::test::spawn(argv, log);
    children_.push_back(pid);
    return pid;
  }

  void stop(pid_t pid) {
    ::kill(pid, SIGTERM);
    EXPECT_GE(vil::test::wait_exit(pid, 10), 0) << "pid " << pid << " did not stop";
    children_.erase(std::remove(children_.begin(), children_.end(), pid), children_.end());
  }

  Outcome run(const std::string& tag, int domain, const std::string& pki) {
    const auto log = [&](const std::string& what) { return vil::test::temp_file("mitm_" + tag + "_" + what, ".log"); };
    const auto db = vil::test::temp_file("mitm_" + tag, ".db");
    vil::test::remove_recording(db);
    const pid_t relay = start("vil-mitm-mid", {vil::test::bin("vil-test-rtps-tamper"), "0"}, log("relay"));
    EXPECT_TRUE(vil::test::wait_for_text(log("relay"), "forwarding", 10)) << vil::test::read_file(log("relay"));
    std::vector<std::string> common = {"--domain", std::to_string(domain), "--mode", "realtime", "--transport", "udp"};
    if (!pki.empty()) common.insert(common.end(), {"--secure", pki});
    const auto with = [&](std::vector<std::string> argv) {
      argv.insert(argv.end(), common.begin(), common.end());
      return argv;
    };
    std::vector<pid_t> stack = {
        start("vil-mitm-right", with({vil::test::bin("vil-recorder"), "--output", db}), log("recorder")),
        start("vil-mitm-right", with({vil::test::bin("vil-twin"), "--scenario", "scenarios/short.yaml"}), log("twin")),
        start("vil-mitm-right", with({vil::test::bin("vil-actuator")}), log("actuator")),
        start("vil-mitm-left", with({vil::test::bin("vil-planner")}), log("planner"))};
    Outcome o;
    EXPECT_TRUE(vil::test::wait_for_text(log("actuator"), "fail-safe: ENGAGED", 90))
        << vil::test::read_file(log("actuator"));
    std::this_thread::sleep_for(std::chrono::seconds(2));
    const std::int64_t change_ns = steady_ns();
    ::kill(relay, SIGUSR1);
    if (vil::test::wait_for_text(log("actuator"), "fail-safe: FAILSAFE (", 5)) {
      o.detection_s = 1e-9 * static_cast<double>(steady_ns() - change_ns);
    }
    std::this_thread::sleep_for(std::chrono::seconds(1));
    for (auto it = stack.rbegin(); it != stack.rend(); ++it) stop(*it);
    stop(relay);
    o.relay_log = vil::test::read_file(log("relay"));
    o.actuator_log = vil::test::read_file(log("actuator"));
    const auto at = o.actuator_log.find("fail-safe: FAILSAFE (");
    if (at != std::string::npos) {
      const auto from = at + std::string("fail-safe: FAILSAFE (").size();
      o.failsafe_reason = o.actuator_log.substr(from, o.actuator_log.find(')', from) - from);
    }
    const auto dump = vil::test::run_command(vil::test::bin("vil") + " dump " + db + " --topic control/command", 60);
    EXPECT_EQ(dump.exit_code, 0) << dump.output.substr(0, 2000);
    std::istringstream lines(dump.output);
    for (std::string line; std::getline(lines, line);) {
      if (line.empty() || line.front() != '{') continue;
      const auto sample = nlohmann::json::parse(line);
      if (sample.at("receive_stamp_ns").get<std::int64_t>() <= change_ns + kInFlightNs) continue;
      ++o.commands_after;
      // The relay inverts the last byte: the most significant of road_curvature_1pm.
      if (std::fabs(sample.at("data").at("road_curvature_1pm").get<double>()) > 1.0) ++o.changed_commands_after;
    }
    vil::test::remove_recording(db);
    return o;
  }

 private:
  std::vector<pid_t> children_;
};

std::string make_pki() {
  const auto dir = vil::test::temp_file("mitm_pki", "");
  const auto made = vil::test::run_command(
      std::string(VIL_DEPLOY_DIR) + "/security/make_pki.sh " + dir + " " + vil::test::bin("vil"), 60);
  EXPECT_EQ(made.exit_code, 0) << made.output;
  return dir;
}

}  // namespace

TEST_F(Mitm, UnderDdsSecurityNothingTheRelayChangedIsDeliveredAndTheUnitFailsSafeAsOnLoss) {
  const auto o = run("secure", 94, make_pki());
  EXPECT_NE(o.relay_log.find(" changed, "), std::string::npos) << o.relay_log;
  EXPECT_EQ(o.relay_log.find(" 0 changed, "), std::string::npos) << "the relay changed nothing: " << o.relay_log;
  EXPECT_EQ(o.commands_after, 0) << "a command the relay changed was delivered";
  const std::vector<std::string> loss = {"control command timeout", "control command DDS deadline missed",
                                         "planner heartbeat lost"};
  EXPECT_NE(std::find(loss.begin(), loss.end(), o.failsafe_reason), loss.end())
      << "FAILSAFE (" << o.failsafe_reason << "), not the loss of the planner's data:\n"
      << o.actuator_log;
  // The command timeout is 0.2 s; the log is polled.
  EXPECT_GE(o.detection_s, 0.0);
  EXPECT_LT(o.detection_s, 1.0);
}

TEST_F(Mitm, WithoutSecurityTheChangedCommandsAreDelivered) {
  const auto o = run("plain", 95, "");
  EXPECT_GT(o.changed_commands_after, 0) << o.commands_after << " commands after the change; relay: " << o.relay_log;
}
