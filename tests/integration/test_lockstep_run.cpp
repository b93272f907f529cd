// Integration: the three real processes (and the recorder) over real DDS in lockstep.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include "clock.h"
#include "planner_snapshot.hpp"
#include "process_helpers.hpp"
#include "vil/dds/cdr.hpp"
#include "vil/recording/recording.hpp"

using vil::test::bin;
using vil::test::run_command;

namespace {

std::string record_run(const std::string& tag, int domain, int seed, double duration_s,
                       const std::string& extra_args = "") {
  const auto path = vil::test::temp_file(tag, ".db");
  vil::test::remove_recording(path);
  const auto r = run_command(bin("vil") + " run --mode lockstep --scenario " + VIL_DEPLOY_DIR +
                             "/scenarios/short.yaml --duration-s " + std::to_string(duration_s) + " --seed " +
                             std::to_string(seed) + " --domain " + std::to_string(domain) + " --record " + path + " " +
                             extra_args);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return path;
}

std::map<std::string, std::string> digests(const std::string& path) {
  auto reader = vil::recording::RecordingReader::open(path);
  EXPECT_TRUE(reader.ok());
  std::map<std::string, std::string> out;
  auto all = reader.value()->payload_digests();
  EXPECT_TRUE(all.ok());
  for (const auto& [topic, hex] : all.value()) {
    out[topic] = hex;
  }
  return out;
}

vil::msg::ClockAck decode_ack(const vil::recording::RecordedSample& s) {
  vil::msg::ClockAck ack;
  EXPECT_TRUE(vil::dds::from_cdr(s.data, ack));
  return ack;
}

}  // namespace

TEST(LockstepRun, ThousandTicksAreAcknowledgedByEveryProcessThatWorksOnThemAndEveryTopicFlows) {
  const auto path = record_run("ticks", 31, 1, 10.0);  // 10 s at the 10 ms step: 1000 ticks
  auto reader = vil::recording::RecordingReader::open(path);
  ASSERT_TRUE(reader.ok());

  std::map<std::string, std::map<std::uint64_t, std::uint64_t>> acked;  // process -> tick -> its next tick
  ASSERT_TRUE(reader.value()
                  ->for_each("clock/ack",
                             [&](const vil::recording::RecordedSample& s) {
                               const auto ack = decode_ack(s);
                               acked[s.source][ack.tick()] = ack.next_tick();
                               return true;
                             })
                  .ok());
  // The actuator unit (100 Hz loop, CAN link) works on every tick. (The
  // recorder exits before the acks of the closing tick 1001 reach it.)
  for (std::uint64_t k = 0; k <= 1000; ++k) {
    ASSERT_TRUE(acked["vil-actuator"].count(k)) << "vil-actuator did not acknowledge tick " << k;
  }
  // The planner works when its 20 Hz MPC (or 1 Hz planner) is due: tick 1,
  // then every fifth; the recorder at its 1 Hz heartbeat. Each says in its
  // ack which tick it works on next, and that is the next one it acknowledges.
  std::set<std::uint64_t> planner_ticks = {0, 1};
  for (std::uint64_t k = 5; k <= 1000; k += 5) planner_ticks.insert(k);
  std::set<std::uint64_t> got;
  for (const auto& [tick, next] : acked["vil-planner"]) got.insert(tick);
  EXPECT_EQ(got, planner_ticks);
  for (const char* process : {"vil-planner", "vil-recorder"}) {
    const auto& ticks = acked[process];
    ASSERT_GE(ticks.size(), 3u) << process;
    for (auto it = ticks.begin(); std::next(it) != ticks.end(); ++it) {
      const std::uint64_t next_acked = std::next(it)->first;
      EXPECT_EQ(it->second, next_acked) << process << " at tick " << it->first;
    }
  }
  EXPECT_LE(acked["vil-recorder"].size(), 14u) << "the recorder worked on more ticks than its heartbeat needs";

  // Tick 1's manifest lists each follower's handshake ack, and every follower
  // works on tick 1: none acknowledges it before it holds them all (a recorder
  // whose reader matched an ack's writer late waits for the repair).
  std::set<std::string> listed_acks;
  ASSERT_TRUE(reader.value()
                  ->for_each("clock/tick",
                             [&](const vil::recording::RecordedSample& s) {
                               vil::msg::ClockTick tick;
                               EXPECT_TRUE(vil::dds::from_cdr(s.data, tick));
                               if (tick.tick() != 1) return true;
                               for (const auto& ref : tick.manifest()) {
                                 if (ref.topic() == "clock/ack") listed_acks.insert(ref.source());
                               }
                               return false;
                             })
                  .ok());
  EXPECT_EQ(listed_acks, (std::set<std::string>{"vil-actuator", "vil-planner", "vil-recorder"}));
  for (const char* process : {"vil-actuator", "vil-planner", "vil-recorder"}) {
    EXPECT_TRUE(acked[process].count(1)) << process << " did not work on tick 1";
  }

  // Each tick lists as working exactly the processes that acknowledged it:
  // the ones the master waits for, and the only ones its content filter lets
  // the tick reach (a recorder that records clock/tick still gets them all).
  std::size_t ticks_checked = 0;
  ASSERT_TRUE(reader.value()
                  ->for_each("clock/tick",
                             [&](const vil::recording::RecordedSample& s) {
                               vil::msg::ClockTick tick;
                               EXPECT_TRUE(vil::dds::from_cdr(s.data, tick));
                               if (tick.tick() < 2 || tick.tick() > 1000) return true;
                               std::set<std::string> ackers;
                               for (const auto& [process, ticks] : acked) {
                                 if (ticks.count(tick.tick())) ackers.insert(process);
                               }
                               EXPECT_EQ(std::set<std::string>(tick.working().begin(), tick.working().end()), ackers)
                                   << "tick " << tick.tick();
                               ++ticks_checked;
                               return true;
                             })
                  .ok());
  EXPECT_EQ(ticks_checked, 999u);

  // Every topic that has a writer in this run carried samples, each writer's
  // sequence numbers strictly increasing with no gap.
  const std::set<std::string> expected = {
      "clock/tick",      "clock/ack",          "localization",    "world/vehicles",  "spat",
      "plan/trajectory", "plan/lane_decision", "control/command", "actuator/status", "health/heartbeat"};
  std::map<std::pair<std::string, std::string>, std::uint64_t> last;
  std::map<std::string, std::uint64_t> count;
  ASSERT_TRUE(reader.value()
                  ->for_each("",
                             [&](const vil::recording::RecordedSample& s) {
                               auto& prev = last[{s.topic, s.source}];
                               EXPECT_EQ(s.sequence_number, prev + 1) << s.topic << " from " << s.source;
                               prev = s.sequence_number;
                               ++count[s.topic];
                               return true;
                             })
                  .ok());
  for (const auto& topic : expected) {
    EXPECT_GT(count[topic], 0u) << topic << " carried no samples";
  }
  EXPECT_EQ(count["clock/tick"], 1002u);  // handshake 0, ticks 1..1000, closing tick
  // 20 Hz: the first at tick 1 (0.01 s), then every 50 ms from 0.05 s to 10.0 s.
  EXPECT_EQ(count["control/command"], 201u);
  vil::test::remove_recording(path);
}

namespace {

// "topic <name> received <n>" from the summary `process` logs at exit.
std::uint64_t received(const std::string& log, const std::string& process, const std::string& topic) {
  std::smatch m;
  const std::regex line("\\[" + process + "\\] \\[info\\] topic " + topic + " +received +([0-9]+)");
  return std::regex_search(log, m, line) ? std::stoull(m[1]) : UINT64_MAX;
}

}  // namespace

// A follower receives only the ticks it works on; the recorder, none of the
// samples of a topic it leaves out (its readers still match their writers).
TEST(LockstepRun, AFollowerReceivesOnlyTheTicksItWorksOnAndTheRecorderNoneOfAnExcludedTopic) {
  const auto path = vil::test::temp_file("filtered", ".db");
  vil::test::remove_recording(path);
  const auto r = run_command(bin("vil") + " run --mode lockstep --scenario " + VIL_DEPLOY_DIR +
                             "/scenarios/short.yaml --duration-s 2 --seed 1 --domain 39 --record " + path +
                             " --record-exclude clock/tick,clock/ack");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(received(r.output, "vil-actuator", "clock/tick"), 202u) << "ticks 0..201: it works on every one";
  // The handshake, tick 1, every fifth tick to 200 and the closing tick 201.
  EXPECT_EQ(received(r.output, "vil-planner", "clock/tick"), 43u) << r.output;
  EXPECT_LE(received(r.output, "vil-recorder", "clock/tick"), 6u) << r.output;
  EXPECT_EQ(received(r.output, "vil-recorder", "clock/ack"), 0u) << r.output;
  EXPECT_GT(received(r.output, "vil-twin", "clock/ack"), 202u) << "the master still hears every ack";
  vil::test::remove_recording(path);
}

TEST(LockstepRun, RecordExcludeLeavesOutTheNamedTopicsAndKeepsEveryOther) {
  const auto path = record_run("exclude", 37, 1, 2.0, "--record-exclude clock/tick,clock/ack");
  auto reader = vil::recording::RecordingReader::open(path);
  ASSERT_TRUE(reader.ok());
  std::map<std::string, std::uint64_t> count;
  ASSERT_TRUE(reader.value()
                  ->for_each("",
                             [&](const vil::recording::RecordedSample& s) {
                               ++count[s.topic];
                               return true;
                             })
                  .ok());
  EXPECT_EQ(count["clock/tick"], 0u);
  EXPECT_EQ(count["clock/ack"], 0u);
  // The lockstep still ran and the recorder was still its participant: every step's state is there.
  EXPECT_EQ(count["control/command"], 41u);  // 20 Hz over 2 s, and the first at tick 1
  EXPECT_GT(count["localization"], 0u);
  EXPECT_GT(count["vehicle/state"] + count["actuator/status"], 0u);
  // Dumping an excluded topic says why there is nothing to print.
  const auto dump = run_command(bin("vil") + " dump " + path + " --topic clock/tick");
  EXPECT_EQ(dump.exit_code, 0) << dump.output;
  EXPECT_NE(
      dump.output.find("no sample of 'clock/tick' (it was recorded with the topic excluded: clock/tick,clock/ack)"),
      std::string::npos)
      << dump.output;
  vil::test::remove_recording(path);
}

TEST(LockstepRun, RecorderRefusesToExcludeATopicThatDoesNotExist) {
  const auto path = vil::test::temp_file("exclude_bad", ".db");
  vil::test::remove_recording(path);
  const auto r = run_command(bin("vil-recorder") + " --domain 38 --mode lockstep --exclude clock/tock -o " + path, 20);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--exclude: 'clock/tock' is not a topic"), std::string::npos) << r.output;
  vil::test::remove_recording(path);
}

TEST(LockstepRun, SameSeedGivesIdenticalPayloadsAndAnotherSeedDoesNot) {
  const auto a = record_run("det_a", 32, 5, 3.0);
  const auto b = record_run("det_b", 33, 5, 3.0);
  const auto c = record_run("det_c", 34, 6, 3.0);
  const auto da = digests(a);
  const auto db = digests(b);
  const auto dc = digests(c);
  EXPECT_FALSE(da.empty());
  EXPECT_EQ(da, db);
  EXPECT_NE(da.at("world/vehicles"), dc.at("world/vehicles"));
  for (const auto& p : {a, b, c}) {
    vil::test::remove_recording(p);
  }
}

TEST(LockstepRun, DumpPrintsDecodedSamplesAsJsonLines) {
  const auto path = record_run("dump", 35, 1, 2.0);
  const auto r = run_command(bin("vil") + " dump " + path + " --topic plan/trajectory");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("\"topic\":\"plan/trajectory\""), std::string::npos);
  EXPECT_NE(r.output.find("\"planner\":\"PLANNER_LANE_KEEPING\""), std::string::npos) << r.output.substr(0, 500);
  EXPECT_NE(r.output.find("\"points\":[{"), std::string::npos);
  const auto typo = run_command(bin("vil") + " dump " + path + " --topic plan/trajectroy");
  EXPECT_EQ(typo.exit_code, 2) << typo.output;
  EXPECT_NE(typo.output.find("--topic: 'plan/trajectroy' is not a topic of this runtime ("), std::string::npos)
      << typo.output;
  EXPECT_NE(typo.output.find("plan/trajectory"), std::string::npos) << "the topics are listed: " << typo.output;
  vil::test::remove_recording(path);
}

TEST(LockstepRun, SnapshotExportedFromARecordingPlansOffline) {
  const auto path = record_run("snapshot", 36, 1, 3.0);
  const auto snapshot = vil::test::temp_file("snapshot", ".yaml");
  const auto exported = run_command(bin("vil") + " dump " + path + " --snapshot-at 2.0 > " + snapshot);
  ASSERT_EQ(exported.exit_code, 0) << exported.output;
  const auto after_end = run_command(bin("vil") + " dump " + path + " --snapshot-at 30");
  EXPECT_EQ(after_end.exit_code, 2) << after_end.output;
  EXPECT_NE(after_end.output.find("--snapshot-at: 30 s is after the end of " + path + " (its last sample at "),
            std::string::npos)
      << after_end.output;
  const auto negative = run_command(bin("vil") + " dump " + path + " --snapshot-at -1");
  EXPECT_NE(negative.exit_code, 0) << "a negative time dumped the recording instead";
  EXPECT_NE(negative.output.find("--snapshot-at: -1 is not zero or a positive number"), std::string::npos)
      << negative.output.substr(0, 400);
  const auto planned = run_command(bin("vil") + " plan " + snapshot);
  ASSERT_EQ(planned.exit_code, 0) << planned.output << vil::test::read_file(snapshot);
  EXPECT_NE(planned.output.find("\"lane_decision\":{"), std::string::npos) << planned.output;
  EXPECT_NE(planned.output.find("\"solver_status\":\"Solve_Succeeded\""), std::string::npos) << planned.output;
  // Read as vil plan reads it: the recording carries no road, and every
  // signal its predicted next colours (the next-green-window rule uses them).
  const auto read = vil::planner_node::read_planner_snapshot(snapshot);
  ASSERT_TRUE(read.ok()) << read.error().message;
  EXPECT_FALSE(read.value().road.has_value());
  EXPECT_EQ(read.value().inputs.time_s, 2.0);
  EXPECT_GT(read.value().inputs.vehicles.size(), 0U);
  const auto& signals = read.value().inputs.signals;
  EXPECT_GT(signals.size(), 0U);
  for (const auto& signal : signals) EXPECT_FALSE(signal.next_phases.empty()) << signal.stop_line_s_m;
  vil::test::remove_recording(path);
}

TEST(LockstepRun, ExampleSnapshotChangesLaneAwayFromTheQueue) {
  const auto r = run_command(bin("vil") + " plan " + VIL_DEPLOY_DIR + "/scenarios/snapshot_example.yaml");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("\"planner\":\"lane_change\""), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("\"rule\":\"only one lane PASS: take it\""), std::string::npos) << r.output;
  std::size_t points = 0;
  for (auto at = r.output.find("\"t_s\":"); at != std::string::npos; at = r.output.find("\"t_s\":", at + 1)) {
    ++points;
  }
  EXPECT_EQ(points, 50u) << "expected 50 trajectory points";
}

// The lane planner (issue 37) replays offline: its decision is the
// snapshot's alone, the same on every replay.
TEST(LockstepRun, TheLanePlannerReplaysASnapshotToTheSameDecision) {
  const auto path = vil::test::write_deploy_file("lane_planner_snapshot", "scenarios/snapshot_example.yaml",
                                                 "strategy: proposed", "strategy: lane_planner");
  const auto decision = [&] {
    const auto r = run_command(bin("vil") + " plan " + path);
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return r.output.substr(0, r.output.find("\"planner\":"));
  };
  const auto first = decision();
  EXPECT_NE(first.find("\"rule\":\"lane planner: least predicted energy and time over the next lights\""),
            std::string::npos)
      << first;
  EXPECT_EQ(decision(), first);
}

TEST(LockstepRun, ASnapshotIsPlannedAsTheOneThatConfirmsALaneChange) {
  const auto config =
      vil::test::write_config("planner_confirm", "planner.yaml", "confirm_plans: 1", "confirm_plans: 3");
  const auto r =
      run_command(bin("vil") + " plan --config " + config + " " + VIL_DEPLOY_DIR + "/scenarios/snapshot_example.yaml");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("\"planner\":\"lane_change\""), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("lane_change.confirm_plans 3 taken as 1"), std::string::npos) << r.output;
}

// A green 8 s old at 1120 m; in lane 0 a car stands 2 m before the line and
// `lane_0_vehicle` is a second one (with its turn signal, if any).
std::string green_snapshot(const std::string& lane_0_vehicle) {
  const auto path = vil::test::temp_file("green_snapshot", ".yaml");
  std::ofstream(path)
      << "time_s: 100\nstrategy: proposed\n"
      << "road: {lane_count: 2, lane_width_m: 3.5, speed_limit_mps: 13.9}\n"
      << "ego: {s_m: 1000, speed_mps: 10, e_y_m: 0, e_psi_rad: 0, lane_index: 0, torque_nm: 0, "
      << "curvature_1pm: 0}\n"
      << "vehicles:\n"
      << "  - {lane_index: 0, s_m: 1118, lateral_offset_m: 0, speed_mps: 0, length_m: 4.6, width_m: 1.8}\n"
      << "  - " << lane_0_vehicle << "\n"
      << "signals:\n"
      << "  - {stop_line_s_m: 1120, lanes: [\"0\", \"1\"], phase: GREEN, remaining_s: 20, "
      << "green_elapsed_s: 8}\n";
  return path;
}

// planner.yaml with the shared-lane rules on.
std::string shared_lane_config() {
  const auto path = vil::test::temp_file("planner_shared_lane", ".yaml");
  std::ifstream in(std::string(VIL_DEPLOY_DIR) + "/config/planner.yaml");
  std::ofstream out(path);
  std::string line;
  while (std::getline(in, line)) {
    if (line.find("left_turner_blocks:") != std::string::npos) line = "    left_turner_blocks: true";
    if (line.find("blocked_queue_rule:") != std::string::npos) line = "    blocked_queue_rule: true";
    out << line << "\n";
  }
  return " --config " + path;
}

TEST(LockstepRun, ASnapshotsGreenAgeAndTurnSignalsReachTheLaneSelector) {
  const std::string car = "{lane_index: 0, s_m: 1060, lateral_offset_m: 0, speed_mps: 0, length_m: 4.6, width_m: 1.8";
  const auto config = shared_lane_config();
  const auto off = run_command(bin("vil") + " plan " + green_snapshot(car + ", turn_signal: left}"));
  ASSERT_EQ(off.exit_code, 0) << off.output;
  EXPECT_EQ(off.output.find("signals a left turn"), std::string::npos) << "the rules are off by default";
  const auto blocked = run_command(bin("vil") + " plan " + green_snapshot(car + "}") + config);
  ASSERT_EQ(blocked.exit_code, 0) << blocked.output;
  EXPECT_NE(blocked.output.find("standing at the stop line in green: blocked"), std::string::npos) << blocked.output;
  EXPECT_NE(blocked.output.find("\"target_lane\":1"), std::string::npos) << blocked.output;
  const auto turner = run_command(bin("vil") + " plan " + green_snapshot(car + ", turn_signal: left}") + config);
  ASSERT_EQ(turner.exit_code, 0) << turner.output;
  EXPECT_NE(turner.output.find("signals a left turn"), std::string::npos) << turner.output;
  const auto bad = run_command(bin("vil") + " plan " + green_snapshot(car + ", turn_signal: up}"));
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_NE(bad.output.find("'vehicles[1].turn_signal': value 'up' is not one of"), std::string::npos) << bad.output;
}

// The example's queue at red, with a car ahead in lane 1 at `accel_mps2`.
std::string snapshot_with_lane_1_car_ahead(double accel_mps2) {
  const auto path = vil::test::temp_file("accel_snapshot", ".yaml");
  std::string text = vil::test::read_file(std::string(VIL_DEPLOY_DIR) + "/scenarios/snapshot_example.yaml");
  const std::string key = "signals:";
  text.insert(text.find(key),
              "  - {lane_index: 1, s_m: 1030.0, lateral_offset_m: 0.0, speed_mps: 10.0, length_m: 4.6, "
              "width_m: 1.8, accel_mps2: " +
                  std::to_string(accel_mps2) + "}\n");
  std::ofstream(path) << text;
  return path;
}

double last_planned_s_m(const std::string& json) {
  const auto at = json.rfind("\"s_m\":");
  return at == std::string::npos ? -1.0 : std::stod(json.substr(at + 6));
}

// Without the planner's 1 s CPU budget per solve: the sanitizer tier, on a
// loaded machine, once took 1.6 s of CPU for the lane change here.
TEST(LockstepRun, ASnapshotsAccelerationsReachTheLaneChangePrediction) {
  const auto steady = run_command(bin("vil") + " plan --no-cpu-limit " + snapshot_with_lane_1_car_ahead(0.0));
  const auto braking = run_command(bin("vil") + " plan --no-cpu-limit " + snapshot_with_lane_1_car_ahead(-3.0));
  ASSERT_EQ(steady.exit_code, 0) << steady.output;
  ASSERT_EQ(braking.exit_code, 0) << braking.output;
  EXPECT_NE(steady.output.find("\"planner\":\"lane_change\""), std::string::npos) << steady.output;
  EXPECT_NE(braking.output.find("\"planner\":\"lane_change\""), std::string::npos) << braking.output;
  // A car that stops 17 m on is not one driving on at 10 m/s: the plans differ.
  EXPECT_GT(std::fabs(last_planned_s_m(braking.output) - last_planned_s_m(steady.output)), 1.0) << steady.output << "\n"
                                                                                                << braking.output;
  const auto bad = run_command(bin("vil") + " plan " + snapshot_with_lane_1_car_ahead(-40.0));
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_NE(bad.output.find("vehicles[2].accel_mps2"), std::string::npos) << bad.output;
}

TEST(LockstepRun, BadSnapshotIsRefusedWithTheKey) {
  const auto snapshot = vil::test::temp_file("badsnap", ".yaml");
  std::ofstream(snapshot) << "time_s: 1\nstrategy: greedy\n";
  const auto r = run_command(bin("vil") + " plan " + snapshot);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("'strategy': value 'greedy' is not one of"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("missing key 'ego'"), std::string::npos) << r.output;
}
