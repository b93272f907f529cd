// Integration: the closed loop through the vehicle. Planner -> control/command
// -> actuator unit -> ACT_CMD on CAN -> virtual vehicle in the twin -> sensor
// frames on CAN -> actuator unit -> vehicle/state; twin -> localization -> planner.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>

#include "actuator.h"
#include "localization.h"
#include "process_helpers.hpp"
#include "vehicle.h"
#include "vil/dds/cdr.hpp"
#include "vil/recording/recording.hpp"
#include "world.h"

using vil::test::bin;
using vil::test::run_command;

namespace {

std::string run_can(const std::string& tag, int domain, double duration_s) {
  const auto path = vil::test::temp_file(tag, ".db");
  vil::test::remove_recording(path);
  const auto r = run_command(bin("vil") + " run --mode lockstep --vehicle can --scenario " + VIL_DEPLOY_DIR +
                             "/scenarios/short.yaml --duration-s " + std::to_string(duration_s) + " --domain " +
                             std::to_string(domain) + " --record " + path);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return path;
}

}  // namespace

TEST(ClosedLoopCan, ActuatorEngagesAndDrivesTheVirtualVehicleWithoutFailsafe) {
  const auto path = run_can("loop", 61, 20.0);
  auto reader = vil::recording::RecordingReader::open(path);
  ASSERT_TRUE(reader.ok());
  std::map<std::string, std::uint64_t> count;
  bool engaged = false;
  bool failsafe = false;
  std::set<std::string> valid_while_engaged;
  std::uint64_t e2e_errors = 0;
  double first_s = -1.0, last_s = 0.0, max_speed = 0.0;
  ASSERT_TRUE(reader.value()
                  ->for_each("",
                             [&](const vil::recording::RecordedSample& s) {
                               ++count[s.topic];
                               if (s.topic == "actuator/status") {
                                 vil::msg::ActuatorStatus st;
                                 EXPECT_TRUE(vil::dds::from_cdr(s.data, st));
                                 engaged = engaged || st.state() == vil::msg::ACTUATOR_ENGAGED;
                                 failsafe = failsafe || st.state() == vil::msg::ACTUATOR_FAILSAFE;
                                 for (const auto& c : st.e2e_checks()) {
                                   e2e_errors += c.errors_total();
                                   if (st.state() == vil::msg::ACTUATOR_ENGAGED && c.state() == vil::msg::E2E_VALID)
                                     valid_while_engaged.insert(c.message());
                                 }
                               } else if (s.topic == "localization") {
                                 vil::msg::Localization loc;
                                 EXPECT_TRUE(vil::dds::from_cdr(s.data, loc));
                                 if (first_s < 0.0) first_s = loc.s_m();
                                 last_s = loc.s_m();
                               } else if (s.topic == "vehicle/state") {
                                 vil::msg::VehicleState vs;
                                 EXPECT_TRUE(vil::dds::from_cdr(s.data, vs));
                                 max_speed = std::max(max_speed, vs.speed_mps());
                               }
                               return true;
                             })
                  .ok());
  EXPECT_TRUE(engaged);
  EXPECT_FALSE(failsafe);
  // Every CAN message's end-to-end check and the command's on actuator/status, VALID while engaged, no error on a
  // clean link.
  EXPECT_EQ(valid_while_engaged, (std::set<std::string>{"WHEEL_SPEEDS", "VEHICLE_DYNAMICS", "STEER_DRIVER",
                                                        "POWERTRAIN_ENERGY", "control/command"}));
  EXPECT_EQ(e2e_errors, 0u);
  // 100 Hz vehicle state and 10 Hz energy from CAN, for 20 s.
  EXPECT_GE(count["vehicle/state"], 1990u);
  EXPECT_GE(count["energy/measurement"], 195u);
  EXPECT_GT(max_speed, 3.0);
  EXPECT_GT(last_s - first_s, 60.0) << "the ego did not travel";
  vil::test::remove_recording(path);
}

TEST(ClosedLoopCan, LockstepWithTheCanLinkIsBitIdentical) {
  const auto a = run_can("det1", 62, 4.0);
  const auto b = run_can("det2", 63, 4.0);
  const auto digest = [](const std::string& p) {
    auto r = vil::recording::RecordingReader::open(p);
    auto d = r.value()->payload_digests();
    return d.ok() ? d.value() : std::vector<std::pair<std::string, std::string>>{};
  };
  const auto da = digest(a);
  EXPECT_FALSE(da.empty());
  EXPECT_EQ(da, digest(b));
  vil::test::remove_recording(a);
  vil::test::remove_recording(b);
}

TEST(ClosedLoopCan, EgoDrivesThroughTheShortScenarioWithFollowersAndNoCollisionOrEmergencyBraking) {
  const auto db = vil::test::temp_file("sumo_loop", ".db");
  const auto summary = vil::test::temp_file("sumo_loop", ".json");
  vil::test::remove_recording(db);
  const auto r = run_command(bin("vil") + " run --mode lockstep --vehicle can --scenario " + VIL_DEPLOY_DIR +
                                 "/scenarios/short.yaml --duration-s 400 --domain 66 --seed 1 --record " + db +
                                 " --summary " + summary,
                             280);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string s = vil::test::read_file(summary);
  EXPECT_NE(s.find("\"collisions\":0,"), std::string::npos) << s;
  EXPECT_NE(s.find("\"emergency_braking\":0,"), std::string::npos) << s;
  EXPECT_NE(s.find("\"route_complete\":true"), std::string::npos) << s;
  // Followers: a SUMO vehicle behind the ego in its own lane, within 40 m, at some time.
  auto reader = vil::recording::RecordingReader::open(db);
  ASSERT_TRUE(reader.ok());
  double ego_s = 0.0;
  int ego_lane = 0, steps_with_follower = 0;
  ASSERT_TRUE(reader.value()
                  ->for_each("",
                             [&](const vil::recording::RecordedSample& sample) {
                               if (sample.topic == "localization") {
                                 vil::msg::Localization loc;
                                 EXPECT_TRUE(vil::dds::from_cdr(sample.data, loc));
                                 ego_s = loc.s_m();
                                 ego_lane = loc.lane_index();
                               } else if (sample.topic == "world/vehicles") {
                                 vil::msg::WorldVehicles w;
                                 EXPECT_TRUE(vil::dds::from_cdr(sample.data, w));
                                 const bool follower =
                                     std::any_of(w.vehicles().begin(), w.vehicles().end(), [&](const auto& v) {
                                       return v.lane_index() == ego_lane && v.s_m() < ego_s && v.s_m() > ego_s - 40.0;
                                     });
                                 steps_with_follower += follower ? 1 : 0;
                               }
                               return true;
                             })
                  .ok());
  EXPECT_GT(steps_with_follower, 100) << "no SUMO vehicle followed the ego";
  vil::test::remove_recording(db);
}
