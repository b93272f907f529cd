// The lockstep protocol's master and follower driven through scripted
// sequences, without processes or middleware.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include "vil/lockstep/follower.hpp"
#include "vil/lockstep/master.hpp"

namespace {

using vil::lockstep::Ack;
using vil::lockstep::Follower;
using vil::lockstep::Manifest;
using vil::lockstep::Master;
using vil::lockstep::SampleRef;
using vil::lockstep::Tick;
using vil::lockstep::WorkPlan;
using Action = Follower::Action;

constexpr std::int64_t kStep = 10'000'000;

// What a process holds: the samples delivered to it so far.
class Inbox : public vil::lockstep::Holdings {
 public:
  void receive(const SampleRef& r) {
    auto& seq = held_[{r.topic, r.source}];
    seq = std::max(seq, r.sequence_number);
  }
  bool holds(const SampleRef& r) const override {
    const auto it = held_.find({r.topic, r.source});
    return it != held_.end() && it->second >= r.sequence_number;
  }
  bool matched(std::string& missing) const override {
    if (!endpoints_matched) missing = "the planner's reader of localization";
    return endpoints_matched;
  }
  bool endpoints_matched = true;

 private:
  std::map<std::tuple<std::string, std::string>, std::uint64_t> held_;
};

Ack ack_of(const std::string& source, std::uint64_t seq, std::uint64_t tick, std::uint64_t next_tick,
           Manifest published = {}) {
  return Ack{source, seq, tick, std::move(published), next_tick};
}

TEST(LockstepMaster, TheHandshakeWaitsForEveryPeerAndNamesTheLateOne) {
  Master m("vil-twin", {"vil-twin", "vil-planner", "vil-actuator"}, 100);
  EXPECT_EQ(m.handshake().tick, 0u);
  EXPECT_FALSE(m.all_acked());
  m.on_ack(ack_of("vil-planner", 1, 0, 1));
  EXPECT_FALSE(m.all_acked());
  EXPECT_EQ(m.late(), std::vector<std::string>{"vil-actuator"});
  m.on_ack(ack_of("vil-actuator", 1, 0, 1));
  EXPECT_TRUE(m.all_acked());
  EXPECT_TRUE(m.late().empty());
}

TEST(LockstepMaster, AnAckForAnotherTickOrASecondOneFromTheSameSourceIsIgnored) {
  Master m("vil-twin", {"vil-planner", "vil-actuator"}, 100);
  m.handshake();
  m.on_ack(ack_of("vil-planner", 1, 0, 1));
  m.on_ack(ack_of("vil-actuator", 1, 0, 1));
  m.make_tick(1, kStep, kStep, {});
  m.on_ack(ack_of("vil-planner", 2, 0, 2));  // a late ack of the handshake
  EXPECT_EQ(m.late().size(), 2u);
  m.on_ack(ack_of("vil-planner", 3, 1, 2, {{"plan/trajectory", "vil-planner", 1}}));
  m.on_ack(ack_of("vil-planner", 4, 1, 2, {{"plan/trajectory", "vil-planner", 2}}));
  EXPECT_EQ(m.late(), std::vector<std::string>{"vil-actuator"});
  const Manifest& required = m.required();
  const auto trajectory =
      std::count_if(required.begin(), required.end(), [](const SampleRef& r) { return r.topic == "plan/trajectory"; });
  EXPECT_EQ(trajectory, 1) << "the second ack's samples were not taken";
}

TEST(LockstepMaster, TheNextManifestListsWhatPeersAndMasterPublishedAndTheAcksSortedBySourceAndTopic) {
  Master m("vil-twin", {"vil-planner", "vil-actuator"}, 100);
  m.handshake();
  m.on_ack(ack_of("vil-planner", 1, 0, 1));
  m.on_ack(ack_of("vil-actuator", 1, 0, 1));
  const Manifest handshake_acks = m.required();
  ASSERT_EQ(handshake_acks.size(), 2u);
  EXPECT_EQ(handshake_acks[0], (SampleRef{"clock/ack", "vil-planner", 1}));
  const Tick& t1 = m.make_tick(1, kStep, kStep, {{"localization", "vil-twin", 1}});
  EXPECT_EQ(
      t1.manifest,
      (Manifest{{"clock/ack", "vil-actuator", 1}, {"clock/ack", "vil-planner", 1}, {"localization", "vil-twin", 1}}));
  EXPECT_TRUE(m.required().empty()) << "a tick's manifest takes what the peers published before it";
  m.on_ack(ack_of("vil-actuator", 2, 1, 2, {{"vehicle/state", "vil-actuator", 1}}));
  m.on_ack(ack_of("vil-planner", 2, 1, 2));
  const Tick& t2 = m.make_tick(2, 2 * kStep, kStep, {{"localization", "vil-twin", 2}});
  EXPECT_EQ(t2.manifest, (Manifest{{"clock/ack", "vil-actuator", 2},
                                   {"vehicle/state", "vil-actuator", 1},
                                   {"clock/ack", "vil-planner", 2},
                                   {"localization", "vil-twin", 2}}));
}

TEST(LockstepMaster, APeerWithNoWorkIsNeitherListedNorWaitedForUntilItsNextTick) {
  Master m("vil-twin", {"vil-planner", "vil-actuator"}, 100);
  m.handshake();
  m.on_ack(ack_of("vil-planner", 1, 0, 1));
  m.on_ack(ack_of("vil-actuator", 1, 0, 1));
  m.make_tick(1, kStep, kStep, {});
  m.on_ack(ack_of("vil-planner", 2, 1, 10));  // its next task is due in tick 10
  m.on_ack(ack_of("vil-actuator", 2, 1, 2));
  for (std::uint64_t k = 2; k < 10; ++k) {
    const Tick& t = m.make_tick(k, static_cast<std::int64_t>(k) * kStep, kStep, {});
    EXPECT_EQ(t.working, std::vector<std::string>{"vil-actuator"}) << "tick " << k;
    EXPECT_FALSE(m.all_acked());
    m.on_ack(ack_of("vil-actuator", k + 1, k, k + 1));
    EXPECT_TRUE(m.all_acked()) << "tick " << k << " waited for the planner";
  }
  const Tick& t10 = m.make_tick(10, 10 * kStep, kStep, {});
  EXPECT_EQ(t10.working, (std::vector<std::string>{"vil-planner", "vil-actuator"}));
}

TEST(LockstepMaster, TheClosingTickFollowsTheLastWorkingOneAndWaitsForEveryPeer) {
  Master m("vil-twin", {"vil-planner", "vil-actuator"}, 3);
  m.handshake();
  m.on_ack(ack_of("vil-planner", 1, 0, 1));
  m.on_ack(ack_of("vil-actuator", 1, 0, 1));
  EXPECT_TRUE(m.works_on(3));
  EXPECT_FALSE(m.works_on(4));
  EXPECT_FALSE(m.is_final(3));
  EXPECT_TRUE(m.is_final(4));
  m.make_tick(3, 3 * kStep, kStep, {});
  m.on_ack(ack_of("vil-planner", 2, 3, 50));
  m.on_ack(ack_of("vil-actuator", 2, 3, 4));
  const Tick& closing = m.make_tick(4, 4 * kStep, kStep, {{"localization", "vil-twin", 3}});
  EXPECT_TRUE(closing.final_tick);
  EXPECT_EQ(closing.working.size(), 2u) << "a planner due only later still closes";
  m.on_ack(ack_of("vil-actuator", 3, 4, 5));
  EXPECT_EQ(m.late(), std::vector<std::string>{"vil-planner"});
}

TEST(LockstepMaster, FinishAfterMakesTheNextTickTheClosingOne) {
  Master m("vil-twin", {"vil-planner"}, UINT64_MAX - 1);
  EXPECT_FALSE(m.is_final(1000));
  m.finish_after(7);
  EXPECT_TRUE(m.works_on(7));
  EXPECT_TRUE(m.is_final(8));
  m.finish_after(20);
  EXPECT_TRUE(m.is_final(8)) << "a later finish does not extend the run";
}

TEST(LockstepFollower, NextWorkTickIsTheTickOfItsNextDueTaskAndEveryTickWithALink) {
  const Tick t5{5, 5 * kStep, kStep, {}, false, {}};
  EXPECT_EQ(vil::lockstep::next_work_tick(t5, WorkPlan{false, 100'000'000}), 10u);
  EXPECT_EQ(vil::lockstep::next_work_tick(t5, WorkPlan{false, 100'000'001}), 11u);
  EXPECT_EQ(vil::lockstep::next_work_tick(t5, WorkPlan{false, 20'000'000}), 6u) << "never before the next tick";
  EXPECT_EQ(vil::lockstep::next_work_tick(t5, WorkPlan{true, 100'000'000}), 6u);
  EXPECT_EQ(vil::lockstep::next_work_tick(t5, WorkPlan{false, std::nullopt}), 6u);
  const Tick handshake{};
  EXPECT_EQ(vil::lockstep::next_work_tick(handshake, WorkPlan{false, 100'000'000}), 1u);
}

TEST(LockstepFollower, TheHandshakeWaitsForMatchedEndpoints) {
  Follower f("vil-planner");
  Inbox inbox;
  inbox.endpoints_matched = false;
  EXPECT_EQ(f.step(inbox).action, Action::kWait) << "no tick yet";
  f.on_tick(Tick{});
  const auto wait = f.step(inbox);
  EXPECT_EQ(wait.action, Action::kWait);
  EXPECT_EQ(wait.waiting_for, "the planner's reader of localization");
  inbox.endpoints_matched = true;
  EXPECT_EQ(f.step(inbox).action, Action::kWork);
  const Ack ack = f.acknowledge({}, WorkPlan{false, 50'000'000});
  EXPECT_EQ(ack.tick, 0u);
  EXPECT_EQ(ack.next_tick, 1u);
  EXPECT_FALSE(f.has_pending());
}

TEST(LockstepFollower, ATickWaitsForTheSamplesItsManifestListsFromOtherSources) {
  Follower f("vil-planner");
  Inbox inbox;
  f.on_tick(Tick{1,
                 kStep,
                 kStep,
                 {{"localization", "vil-twin", 4}, {"plan/trajectory", "vil-planner", 9}},
                 false,
                 {"vil-planner"}});
  const auto wait = f.step(inbox);
  EXPECT_EQ(wait.action, Action::kWait);
  EXPECT_EQ(wait.waiting_for, "localization #4 from vil-twin");
  inbox.receive({"localization", "vil-twin", 3});
  EXPECT_EQ(f.step(inbox).action, Action::kWait);
  inbox.receive({"localization", "vil-twin", 4});
  EXPECT_EQ(f.step(inbox).action, Action::kWork) << "its own samples are not waited for";
}

TEST(LockstepFollower, ASampleThatArrivedBeforeTheManifestCoveringItLetsTheTickRunAtOnce) {
  Follower f("vil-actuator");
  Inbox inbox;
  inbox.receive({"control/command", "vil-planner", 12});
  f.on_tick(Tick{3, 3 * kStep, kStep, {{"control/command", "vil-planner", 12}}, false, {"vil-actuator"}});
  EXPECT_EQ(f.step(inbox).action, Action::kWork);
}

TEST(LockstepFollower, TicksBeforeItsNextWorkTickAreSkippedWithoutAnAck) {
  Follower f("vil-planner");
  Inbox inbox;
  f.on_tick(Tick{1, kStep, kStep, {}, false, {"vil-planner"}});
  ASSERT_EQ(f.step(inbox).action, Action::kWork);
  const Ack ack = f.acknowledge({{"plan/trajectory", "vil-planner", 1}}, WorkPlan{false, 5 * kStep});
  EXPECT_EQ(ack.next_tick, 5u);
  EXPECT_EQ(ack.published.size(), 1u);
  f.on_tick(Tick{3, 3 * kStep, kStep, {}, false, {}});  // received with every tick (a recorder's reader)
  EXPECT_EQ(f.step(inbox).action, Action::kSkip);
  EXPECT_EQ(f.ticks_completed(), 3u);
  EXPECT_FALSE(f.has_pending());
  f.on_tick(Tick{5, 5 * kStep, kStep, {}, false, {"vil-planner"}});
  EXPECT_EQ(f.step(inbox).action, Action::kWork);
}

TEST(LockstepFollower, TheClosingTickIsWorkedOnEvenBeforeItsNextWorkTick) {
  Follower f("vil-planner");
  Inbox inbox;
  f.on_tick(Tick{1, kStep, kStep, {}, false, {"vil-planner"}});
  ASSERT_EQ(f.step(inbox).action, Action::kWork);
  (void)f.acknowledge({}, WorkPlan{false, 100 * kStep});
  f.on_tick(Tick{2, 2 * kStep, kStep, {{"localization", "vil-twin", 2}}, true, {"vil-planner"}});
  EXPECT_EQ(f.step(inbox).action, Action::kWait) << "the closing tick's samples are received before exit";
  inbox.receive({"localization", "vil-twin", 2});
  EXPECT_EQ(f.step(inbox).action, Action::kWork);
  EXPECT_TRUE(f.pending().final_tick);
}

TEST(LockstepFollower, ANewerTickReplacesTheHeldOneAndADoneOneIsDropped) {
  Follower f("vil-planner");
  Inbox inbox;
  f.on_tick(Tick{4, 4 * kStep, kStep, {{"localization", "vil-twin", 4}}, false, {"vil-planner"}});
  f.on_tick(Tick{3, 3 * kStep, kStep, {}, false, {"vil-planner"}});
  EXPECT_EQ(f.pending().tick, 4u) << "an older tick does not replace a newer one";
  inbox.receive({"localization", "vil-twin", 4});
  ASSERT_EQ(f.step(inbox).action, Action::kWork);
  (void)f.acknowledge({}, WorkPlan{false, 5 * kStep});
  f.on_tick(Tick{4, 4 * kStep, kStep, {}, false, {"vil-planner"}});  // a repeated delivery
  EXPECT_FALSE(f.has_pending());
}

// A master and two followers exchanging values for a whole run: the
// planner (a 10 Hz task) works on every tenth tick, the actuator unit (a CAN
// link) on every tick, and both on the closing one.
TEST(LockstepProtocol, AScriptedRunEndsWithTheClosingTickAndEachFollowerWorksOnlyOnItsTicks) {
  constexpr std::uint64_t kLastWorkingTick = 30;
  Master master("vil-twin", {"vil-twin", "vil-planner", "vil-actuator"}, kLastWorkingTick);
  Follower planner("vil-planner");
  Follower actuator("vil-actuator");
  Inbox planner_inbox;
  Inbox actuator_inbox;
  std::map<std::string, std::uint64_t> seq;
  std::map<std::string, std::vector<std::uint64_t>> worked;
  const auto work = [&](Follower& f, Inbox& inbox, const std::string& name, const Tick& tick, WorkPlan plan) {
    f.on_tick(tick);
    const bool listed = tick.tick == 0 || tick.final_tick ||
                        std::find(tick.working.begin(), tick.working.end(), name) != tick.working.end();
    const auto step = f.step(inbox);
    if (!listed) {
      EXPECT_EQ(step.action, Action::kSkip) << name << " tick " << tick.tick;
      return;
    }
    ASSERT_EQ(step.action, Action::kWork) << name << " tick " << tick.tick << ": " << step.waiting_for;
    worked[name].push_back(tick.tick);
    Manifest published;
    if (tick.tick != 0 && !tick.final_tick) published.push_back({name + "/out", name, ++seq[name]});
    Ack ack = f.acknowledge(published, plan);
    ack.source = name;
    ack.sequence_number = ++seq[name + "/ack"];
    for (const auto& r : published) {
      planner_inbox.receive(r);
      actuator_inbox.receive(r);
    }
    planner_inbox.receive({"clock/ack", name, ack.sequence_number});
    actuator_inbox.receive({"clock/ack", name, ack.sequence_number});
    master.on_ack(ack);
  };
  const auto planner_plan = [&](const Tick& t) {
    return WorkPlan{false, static_cast<std::int64_t>((t.tick / 10 + 1) * 10) * kStep};
  };
  const Tick& handshake = master.handshake();
  work(planner, planner_inbox, "vil-planner", handshake, WorkPlan{false, 10 * kStep});
  work(actuator, actuator_inbox, "vil-actuator", handshake, WorkPlan{true, kStep});
  ASSERT_TRUE(master.all_acked());
  std::uint64_t last = 0;
  for (std::uint64_t k = 1;; ++k) {
    ASSERT_LE(k, kLastWorkingTick + 1);
    const Tick tick =
        master.make_tick(k, static_cast<std::int64_t>(k) * kStep, kStep, {{"localization", "vil-twin", k}});
    planner_inbox.receive({"localization", "vil-twin", k});
    actuator_inbox.receive({"localization", "vil-twin", k});
    work(planner, planner_inbox, "vil-planner", tick, planner_plan(tick));
    work(actuator, actuator_inbox, "vil-actuator", tick, WorkPlan{true, kStep});
    ASSERT_TRUE(master.all_acked()) << "tick " << k << " late: " << master.late().size();
    last = k;
    if (tick.final_tick) break;
  }
  EXPECT_EQ(last, kLastWorkingTick + 1);
  EXPECT_EQ(worked["vil-planner"], (std::vector<std::uint64_t>{0, 1, 10, 20, 30, 31}));
  EXPECT_EQ(worked["vil-actuator"].size(), kLastWorkingTick + 2);
}

}  // namespace
