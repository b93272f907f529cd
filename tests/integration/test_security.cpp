// Integration: DDS Security (--secure). With the PKI of
// deploy/security/make_pki.sh the legitimate stack runs the closed loop;
// a participant without a certificate from the CA, one with a certificate
// from another CA, and one with a valid certificate but no permission for
// control/command cannot deliver a command to the actuator unit.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <thread>

#include "control.h"
#include "process_helpers.hpp"
#include "vil/artifacts/node_metrics.hpp"
#include "vil/core/clock.hpp"
#include "vil/dds/participant.hpp"

namespace {

const std::string kQos = std::string(VIL_DEPLOY_DIR) + "/qos/vil_qos.xml";

std::string make_pki(const std::string& tag) {
  const auto dir = vil::test::temp_file(tag, "");
  std::filesystem::remove_all(dir);
  const auto r = vil::test::run_command(
      std::string(VIL_DEPLOY_DIR) + "/security/make_pki.sh " + dir + " " + vil::test::bin("vil"), 60);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return dir;
}

const std::string& pki() {
  static const std::string dir = make_pki("pki");
  return dir;
}

// Runs a secured actuator unit alone for a few seconds while `publisher`
// tries to send it commands; returns how many control/command samples it received.
long commands_received(int domain, const std::function<void(int domain)>& publisher) {
  const auto metrics = vil::test::temp_file("secure_actuator_" + std::to_string(domain), ".json");
  std::filesystem::remove(metrics);
  const auto log = vil::test::temp_file("secure_actuator_" + std::to_string(domain), ".log");
  const pid_t actuator =
      vil::test::spawn({vil::test::bin("vil-actuator"), "--domain", std::to_string(domain), "--secure", pki(),
                        "--can-bus", "none", "--peers", "vil-actuator", "--duration-s", "12", "--metrics", metrics},
                       log);
  EXPECT_TRUE(vil::test::wait_for_text(log, "running in realtime mode", 20.0)) << vil::test::read_file(log);
  publisher(domain);
  EXPECT_EQ(vil::test::wait_exit(actuator, 20), 0) << vil::test::read_file(log);
  const auto figures = vil::artifacts::read_node_metrics(metrics);
  if (!figures) {
    ADD_FAILURE() << figures.error().message;
    return -1;
  }
  const auto* command = figures.value().topic("control/command");
  if (command == nullptr) {
    ADD_FAILURE() << "no control/command figures in " << metrics;
    return -1;
  }
  return static_cast<long>(command->received);
}

// Publishes commands for 3 s as `process`, secured with `security_dir` (empty: no security),
// starting once the writer has matched a reader or after 5 s without a match: the secure
// handshake takes seconds on a loaded machine, and a refused writer never matches.
// Returns false when the participant or the writer could not be created.
bool publish_commands(int domain, const std::string& process, const std::string& security_dir) {
  const vil::core::SteadyClock clock;
  vil::dds::ParticipantOptions o;
  o.process = process;
  o.domain_id = domain;
  o.qos_file = kQos;
  o.security_dir = security_dir;
  auto p = vil::dds::Participant::create(o, clock);
  if (!p) return false;
  auto w = p.value()->writer<vil::msg::ControlCommand>(vil::dds::topic::kControlCommand);
  if (!w) return false;
  vil::msg::ControlCommand c;
  c.accel_mps2(0.5);
  for (int i = 0; i < 250 && w.value()->matched_readers() == 0; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  for (int i = 0; i < 150; ++i) {
    w.value()->publish(c);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return true;
}

}  // namespace

TEST(Security, TheLegitimateStackRunsTheClosedLoop) {
  const auto r =
      vil::test::run_command(vil::test::bin("vil") + " run --secure " + pki() +
                                 " --mode realtime --duration-s 10 --domain 98 --scenario scenarios/short.yaml",
                             90);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("fail-safe: ENGAGED"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("FAILSAFE"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("run: completed"), std::string::npos) << r.output;
}

TEST(Security, ThePlannersIdentityDeliversCommands) {
  // The control for the refusals below: the same publisher with the planner's identity gets through.
  bool created = false;
  const long n = commands_received(99, [&](int d) { created = publish_commands(d, "vil-planner", pki()); });
  EXPECT_TRUE(created);
  EXPECT_GT(n, 50);
}

TEST(Security, AParticipantWithoutACertificateDeliversNothing) {
  bool created = false;
  const long n = commands_received(100, [&](int d) { created = publish_commands(d, "vil-planner", ""); });
  EXPECT_TRUE(created) << "an unsecured participant is created; it is the actuator unit that must refuse it";
  EXPECT_EQ(n, 0);
}

TEST(Security, ACertificateFromAnotherCaDeliversNothing) {
  const auto foreign = make_pki("foreign_pki");  // same subjects, a CA of its own
  const long n = commands_received(101, [&](int d) { (void)publish_commands(d, "vil-planner", foreign); });
  EXPECT_EQ(n, 0);
}

TEST(Security, AValidCertificateWithoutPermissionForTheTopicDeliversNothing) {
  // The recorder holds a certificate from the CA but may not publish control/command.
  bool created = true;
  const long n = commands_received(102, [&](int d) { created = publish_commands(d, "vil-recorder", pki()); });
  EXPECT_FALSE(created) << "Access-Permissions let the recorder create a control/command writer";
  EXPECT_EQ(n, 0);
}
