#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <random>
#include <string>
#include <tuple>
#include <vector>

#include "actuator_config.hpp"
#include "vil/safety/fail_safe.hpp"

using namespace vil::safety;

namespace {

constexpr std::int64_t kMs = 1'000'000;

// The shipped deploy/config/actuator.yaml, read as vil-actuator reads it:
// its limits have no value anywhere else.
const vil::actuator_node::ActuatorConfig& shipped() {
  static const vil::actuator_node::ActuatorConfig config = [] {
    auto file = vil::config::ConfigReader::from_file(std::string(VIL_DEPLOY_DIR) + "/config/actuator.yaml");
    EXPECT_TRUE(file.ok()) << (file.ok() ? "" : file.error().message);
    auto section = file.value().section("actuator");
    auto read = vil::actuator_node::read_actuator_config(section);
    file.value().skip("runtime");
    const auto ok = file.value().finish();
    EXPECT_TRUE(ok.ok()) << (ok.ok() ? "" : ok.error().message);
    return read;
  }();
  return config;
}
constexpr auto kDynamics = static_cast<std::size_t>(CanMessage::kVehicleDynamics);

// Drives a FailSafe with healthy streams and lets a test inject one trigger.
class Harness {
 public:
  explicit Harness(AutoEngage auto_engage = AutoEngage::kNever, const SafetyLimits& limits = shipped().limits)
      : fs_(limits, auto_engage) {}

  SafetyInputs healthy() {
    now_ += 10 * kMs;
    stamp_ += 10 * kMs;
    SafetyInputs in;
    in.now_ns = now_;
    in.command = CommandSample{0.5, 0.0, stamp_, now_, {}, ++sequence_, true};
    in.last_heartbeat_ns = now_ - 100 * kMs;
    for (auto& r : in.frames) r = FrameReceipt{1, 0, 0, now_ - 5 * kMs};
    in.vehicle_speed_mps = 0.0;
    return in;
  }
  SafetyState step(const SafetyInputs& in) {
    const auto& st = fs_.step(in);
    if (st.command_accepted) accepted_stamp_ = in.command->source_stamp_ns;
    return st.state;
  }
  // Time passes without a step.
  void skip(std::int64_t ns) {
    now_ += ns;
    stamp_ += ns;
  }
  // The command's sender starts again (its sequence numbers from 1).
  void restart_sender() { sequence_ = 0; }
  SafetyState state() const { return fs_.status().state; }
  std::int64_t accepted_stamp() const { return accepted_stamp_; }
  FailSafe& machine() { return fs_; }

  void reach(SafetyState target) {
    step(healthy());  // every CAN message's check INIT
    step(healthy());  // VALID: -> READY
    if (target == SafetyState::kInit) {
      auto lost = healthy();  // a fault in READY returns to INIT, after a command was seen
      lost.last_heartbeat_ns = lost.now_ns - 5'000 * kMs;
      step(lost);
      return;
    }
    if (target == SafetyState::kReady) return;
    auto engage = healthy();
    engage.engage_request = true;
    step(engage);  // -> ENGAGED
    if (target == SafetyState::kEngaged) return;
    auto in = healthy();
    if (target == SafetyState::kDegraded) in.frames[kDynamics] = FrameReceipt{0, 0, 1, -1};
    if (target == SafetyState::kFailsafe) in.last_heartbeat_ns = in.now_ns - 5'000 * kMs;
    if (target == SafetyState::kManual) in.brake_pedal = true;
    step(in);
  }

 private:
  FailSafe fs_;
  std::int64_t now_ = 1'000 * kMs;
  std::int64_t stamp_ = 1'000 * kMs;
  std::int64_t accepted_stamp_ = -1;
  std::uint64_t sequence_ = 0;
};

enum class Trigger {
  kHealthy,
  kCommandTimeout,
  kDeadlineMissed,
  kHeartbeatLost,
  kStale,
  kFuture,
  kNonMonotonic,
  kUnexpectedSource,
  kBadSequence,
  kNonFinite,
  kOutOfEnvelope,
  kCanTimeout,
  kCanBadCounter,
  kCanBadChecksum,
  kActuatorFault,
  kDriverBrake,
  kEngage,
  kReset,
};
const Trigger kAllTriggers[] = {
    Trigger::kHealthy,       Trigger::kCommandTimeout, Trigger::kDeadlineMissed, Trigger::kHeartbeatLost,
    Trigger::kStale,         Trigger::kFuture,         Trigger::kNonMonotonic,   Trigger::kUnexpectedSource,
    Trigger::kBadSequence,   Trigger::kNonFinite,      Trigger::kOutOfEnvelope,  Trigger::kCanTimeout,
    Trigger::kCanBadCounter, Trigger::kCanBadChecksum, Trigger::kActuatorFault,  Trigger::kDriverBrake,
    Trigger::kEngage,        Trigger::kReset};

// No good VEHICLE_DYNAMICS frame in this step.
void drop_dynamics(SafetyInputs& in) {
  in.frames[kDynamics].good = 0;
  in.frames[kDynamics].last_good_ns = -1;
}

void apply(Trigger t, SafetyInputs& in, std::int64_t previous_stamp) {
  switch (t) {
    case Trigger::kHealthy: break;
    case Trigger::kCommandTimeout: in.command.reset(); break;
    case Trigger::kDeadlineMissed: in.dds_deadline_missed = true; break;
    case Trigger::kHeartbeatLost: in.last_heartbeat_ns = in.now_ns - 2'000 * kMs; break;
    case Trigger::kStale: in.command->source_stamp_ns = in.now_ns - 400 * kMs; break;
    case Trigger::kFuture: in.command->source_stamp_ns = in.now_ns + 200 * kMs; break;
    case Trigger::kNonMonotonic: in.command->source_stamp_ns = previous_stamp; break;
    case Trigger::kUnexpectedSource: in.command->from_planner_source = false; break;
    case Trigger::kBadSequence: in.command->sequence += shipped().limits.command_max_delta_sequence; break;
    case Trigger::kNonFinite: in.command->accel_mps2 = std::numeric_limits<double>::quiet_NaN(); break;
    case Trigger::kOutOfEnvelope: in.command->accel_mps2 = 10.0; break;
    case Trigger::kCanTimeout: drop_dynamics(in); break;
    case Trigger::kCanBadCounter:
      drop_dynamics(in);
      ++in.frames[kDynamics].bad_counter;
      break;
    case Trigger::kCanBadChecksum:
      drop_dynamics(in);
      ++in.frames[kDynamics].bad_checksum;
      break;
    case Trigger::kActuatorFault: in.vehicle_actuator_fault = true; break;
    case Trigger::kDriverBrake: in.brake_pedal = true; break;
    case Trigger::kEngage: in.engage_request = true; break;
    case Trigger::kReset: in.reset_request = true; break;
  }
}

// The next step's inputs with these triggers at once (time skipped first
// where one needs it).
SafetyInputs with_triggers(Harness& h, std::initializer_list<Trigger> triggers) {
  const std::int64_t previous_stamp = h.accepted_stamp();
  std::int64_t skip_ns = 0;
  for (const Trigger t : triggers) {
    if (t == Trigger::kCommandTimeout) skip_ns = std::max<std::int64_t>(skip_ns, 300 * kMs);
    if (t == Trigger::kCanTimeout) skip_ns = std::max<std::int64_t>(skip_ns, 100 * kMs);
  }
  h.skip(skip_ns);
  auto in = h.healthy();
  for (const Trigger t : triggers) apply(t, in, previous_stamp);
  return in;
}

SafetyInputs with_trigger(Harness& h, Trigger t) {
  return with_triggers(h, {t});
}

bool is_fault_trigger(Trigger t) {
  return t != Trigger::kHealthy && t != Trigger::kDriverBrake && t != Trigger::kEngage && t != Trigger::kReset;
}

SafetyState expected(SafetyState from, Trigger t) {
  const bool fault = is_fault_trigger(t);
  const bool frame_error = t == Trigger::kCanBadCounter || t == Trigger::kCanBadChecksum;
  switch (from) {
    case SafetyState::kInit: return fault ? SafetyState::kInit : SafetyState::kReady;
    case SafetyState::kReady:
      if (fault) return SafetyState::kInit;
      return t == Trigger::kEngage ? SafetyState::kEngaged : SafetyState::kReady;
    case SafetyState::kEngaged:
      if (t == Trigger::kDriverBrake) return SafetyState::kManual;
      if (frame_error) return SafetyState::kDegraded;
      return fault ? SafetyState::kFailsafe : SafetyState::kEngaged;
    case SafetyState::kDegraded:
      if (t == Trigger::kDriverBrake) return SafetyState::kManual;
      return fault ? SafetyState::kFailsafe : SafetyState::kDegraded;
    case SafetyState::kFailsafe: return t == Trigger::kReset ? SafetyState::kInit : SafetyState::kFailsafe;
    case SafetyState::kManual: return t == Trigger::kReset ? SafetyState::kInit : SafetyState::kManual;
  }
  return from;
}

}  // namespace

TEST(FailSafe, EveryTriggerInEveryStateLeadsToTheExpectedState) {
  const SafetyState states[] = {SafetyState::kInit,     SafetyState::kReady,    SafetyState::kEngaged,
                                SafetyState::kDegraded, SafetyState::kFailsafe, SafetyState::kManual};
  int cases = 0;
  for (const auto from : states) {
    for (const auto t : kAllTriggers) {
      Harness h;
      h.reach(from);
      ASSERT_EQ(h.state(), from) << "setup";
      const auto next = h.step(with_trigger(h, t));
      EXPECT_EQ(next, expected(from, t)) << "from " << to_string(from) << " trigger " << static_cast<int>(t);
      ++cases;
    }
  }
  EXPECT_EQ(cases, 6 * 18);
}

TEST(FailSafe, EachFaultIsReportedWithItsOwnReason) {
  const std::map<Trigger, Reason> reasons = {{Trigger::kCommandTimeout, Reason::kCommandTimeout},
                                             {Trigger::kDeadlineMissed, Reason::kDeadlineMissed},
                                             {Trigger::kHeartbeatLost, Reason::kPlannerHeartbeatLost},
                                             {Trigger::kStale, Reason::kStaleTimestamp},
                                             {Trigger::kFuture, Reason::kFutureTimestamp},
                                             {Trigger::kNonMonotonic, Reason::kNonMonotonicTimestamp},
                                             {Trigger::kUnexpectedSource, Reason::kCommandUnexpectedSource},
                                             {Trigger::kBadSequence, Reason::kCommandBadSequence},
                                             {Trigger::kNonFinite, Reason::kNonFiniteCommand},
                                             {Trigger::kOutOfEnvelope, Reason::kCommandOutOfEnvelope},
                                             {Trigger::kCanTimeout, Reason::kCanReceiveTimeout},
                                             {Trigger::kActuatorFault, Reason::kVehicleActuatorFault}};
  for (const auto& [trigger, reason] : reasons) {
    Harness h;
    h.reach(SafetyState::kEngaged);
    h.step(with_trigger(h, trigger));
    EXPECT_EQ(h.machine().status().state, SafetyState::kFailsafe) << to_string(reason);
    EXPECT_EQ(h.machine().status().reason, reason) << to_string(h.machine().status().reason);
    EXPECT_TRUE(is_fault(reason));
  }
}

namespace {

// Two triggers at once from ENGAGED: the state reached and the reason that
// wins, highest first. The frame errors alone are tolerated (DEGRADED).
struct Outcome {
  Trigger trigger;
  SafetyState state;
  Reason reason;
};
const Outcome kPrecedence[] = {
    {Trigger::kDriverBrake, SafetyState::kManual, Reason::kDriverBrake},
    {Trigger::kNonFinite, SafetyState::kFailsafe, Reason::kNonFiniteCommand},
    {Trigger::kOutOfEnvelope, SafetyState::kFailsafe, Reason::kCommandOutOfEnvelope},
    {Trigger::kStale, SafetyState::kFailsafe, Reason::kStaleTimestamp},
    {Trigger::kFuture, SafetyState::kFailsafe, Reason::kFutureTimestamp},
    {Trigger::kNonMonotonic, SafetyState::kFailsafe, Reason::kNonMonotonicTimestamp},
    {Trigger::kUnexpectedSource, SafetyState::kFailsafe, Reason::kCommandUnexpectedSource},
    {Trigger::kBadSequence, SafetyState::kFailsafe, Reason::kCommandBadSequence},
    {Trigger::kDeadlineMissed, SafetyState::kFailsafe, Reason::kDeadlineMissed},
    {Trigger::kCommandTimeout, SafetyState::kFailsafe, Reason::kCommandTimeout},
    {Trigger::kHeartbeatLost, SafetyState::kFailsafe, Reason::kPlannerHeartbeatLost},
    {Trigger::kActuatorFault, SafetyState::kFailsafe, Reason::kVehicleActuatorFault},
    {Trigger::kCanTimeout, SafetyState::kFailsafe, Reason::kCanReceiveTimeout},
    {Trigger::kCanBadChecksum, SafetyState::kDegraded, Reason::kCanFrameErrorTolerated},
    {Trigger::kCanBadCounter, SafetyState::kDegraded, Reason::kCanFrameErrorTolerated},
};

// Triggers that write the same input (the command's stamp or acceleration,
// or the command itself) cannot happen together.
bool exclusive(Trigger a, Trigger b) {
  const auto in = [](Trigger t, std::initializer_list<Trigger> group) {
    return std::find(group.begin(), group.end(), t) != group.end();
  };
  const auto stamp = {Trigger::kStale, Trigger::kFuture, Trigger::kNonMonotonic};
  const auto accel = {Trigger::kNonFinite, Trigger::kOutOfEnvelope};
  const auto content = {Trigger::kStale,       Trigger::kFuture,    Trigger::kNonMonotonic, Trigger::kUnexpectedSource,
                        Trigger::kBadSequence, Trigger::kNonFinite, Trigger::kOutOfEnvelope};
  if (in(a, stamp) && in(b, stamp)) return true;
  if (in(a, accel) && in(b, accel)) return true;
  return (a == Trigger::kCommandTimeout && in(b, content)) || (b == Trigger::kCommandTimeout && in(a, content));
}

}  // namespace

TEST(FailSafe, EveryPairOfSimultaneousFaultsEndsAsTheHigherRankedOneSays) {
  constexpr int n = static_cast<int>(std::size(kPrecedence));
  int pairs = 0;
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      const auto& a = kPrecedence[i];
      const auto& b = kPrecedence[j];
      if (exclusive(a.trigger, b.trigger)) continue;
      for (const bool swapped : {false, true}) {
        Harness h;
        h.reach(SafetyState::kEngaged);
        const auto in = swapped ? with_triggers(h, {b.trigger, a.trigger}) : with_triggers(h, {a.trigger, b.trigger});
        h.step(in);
        EXPECT_EQ(h.state(), a.state) << to_string(a.reason) << " with " << to_string(b.reason);
        EXPECT_EQ(h.machine().status().reason, a.reason) << to_string(a.reason) << " with " << to_string(b.reason)
                                                         << ": won " << to_string(h.machine().status().reason);
      }
      ++pairs;
    }
  }
  EXPECT_EQ(pairs, n * (n - 1) / 2 - 3 - 1 - 7);
}

// Random streams of the vehicle's frames (good, corrupt, bad counter, late or
// missing) against what the limits allow: authority only while every check is
// VALID and no message is past its timeout, and lost at once otherwise.
TEST(FailSafe, OnRandomFrameStreamsAuthorityIsHeldOnlyWhileEveryCheckIsValid) {
  const SafetyLimits limits = shipped().limits;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int failsafes = 0, degraded_steps = 0;
  for (int run = 0; run < 200; ++run) {
    Harness h;
    h.reach(SafetyState::kEngaged);
    std::array<std::int64_t, kCanMessageCount> last_good{};
    const double p_bad = 0.002 * (run % 10);
    for (int step = 0; step < 1000 && h.state() != SafetyState::kFailsafe; ++step) {
      auto in = h.healthy();
      if (step == 0) last_good.fill(in.now_ns - 15 * kMs);  // reach()'s last good frames
      for (std::size_t m = 0; m < kCanMessageCount; ++m) {
        auto& r = in.frames[m];
        const double x = u(rng);
        if (x < p_bad) {
          r = FrameReceipt{0, 1, 0, -1};
        } else if (x < 2 * p_bad) {
          r = FrameReceipt{0, 0, 1, -1};
        } else if (x < 2 * p_bad + 0.05) {
          r = FrameReceipt{};  // late or missing this step
        }
        if (r.good > 0) last_good[m] = r.last_good_ns;
      }
      h.step(in);
      bool all_valid = true, timed_out = false;
      for (const auto m : kCanMessages) {
        all_valid = all_valid && h.machine().can_check(m).state() == E2eState::kValid;
        const auto i = static_cast<std::size_t>(m);
        timed_out = timed_out || in.now_ns - last_good[i] > limits.can_rx_timeout_cycles * cycle_time_ns(m);
      }
      ASSERT_EQ(h.machine().has_authority(), all_valid && !timed_out)
          << "run " << run << " step " << step << " state " << to_string(h.state());
      degraded_steps += h.state() == SafetyState::kDegraded ? 1 : 0;
    }
    failsafes += h.state() == SafetyState::kFailsafe ? 1 : 0;
  }
  EXPECT_GT(failsafes, 50) << "the streams must reach the limits often";
  EXPECT_GT(degraded_steps, 100) << "and stay within them often";
}

TEST(FailSafe, FaultsLatchUntilAResetAtStandstill) {
  Harness h;
  h.reach(SafetyState::kFailsafe);
  for (int i = 0; i < 50; ++i) EXPECT_EQ(h.step(h.healthy()), SafetyState::kFailsafe);
  auto moving_reset = h.healthy();
  moving_reset.reset_request = true;
  moving_reset.vehicle_speed_mps = 3.0;
  EXPECT_EQ(h.step(moving_reset), SafetyState::kFailsafe);
  auto reset = h.healthy();
  reset.reset_request = true;
  EXPECT_EQ(h.step(reset), SafetyState::kInit);
  EXPECT_FALSE(h.machine().has_authority());
}

TEST(FailSafe, SecondCorruptFrameWithinTheWindowIsAFailsafeAndQuietWindowRecovers) {
  const int window = shipped().limits.can_e2e.window;
  Harness h;
  h.reach(SafetyState::kDegraded);
  EXPECT_TRUE(h.machine().has_authority());
  auto again = h.healthy();
  again.frames[kDynamics] = FrameReceipt{0, 1, 0, -1};
  EXPECT_EQ(h.step(again), SafetyState::kFailsafe);
  EXPECT_EQ(h.machine().status().reason, Reason::kCanBadChecksum);
  EXPECT_EQ(h.machine().can_check(CanMessage::kVehicleDynamics).state(), E2eState::kInvalid);

  Harness quiet;
  quiet.reach(SafetyState::kDegraded);
  for (int i = 0; i < window - 1; ++i) ASSERT_EQ(quiet.step(quiet.healthy()), SafetyState::kDegraded) << i;
  EXPECT_EQ(quiet.step(quiet.healthy()), SafetyState::kEngaged) << "the error left the window";
}

// Spaced corruption: one corrupt frame in every `spacing` steps of VEHICLE_DYNAMICS.
SafetyState corrupt_every(Harness& h, int spacing, int steps) {
  for (int i = 1; i <= steps && h.state() != SafetyState::kFailsafe; ++i) {
    auto in = h.healthy();
    if (i % spacing == 0) in.frames[kDynamics] = FrameReceipt{0, 1, 0, -1};
    h.step(in);
  }
  return h.state();
}

TEST(FailSafe, SpacedCorruptionWithdrawsAuthorityWhenTwoErrorsShareTheWindow) {
  const int window = shipped().limits.can_e2e.window;
  Harness every_1_5_s;
  every_1_5_s.reach(SafetyState::kEngaged);
  EXPECT_EQ(corrupt_every(every_1_5_s, 150, 400), SafetyState::kFailsafe) << "a corrupt frame every 1.5 s";
  EXPECT_EQ(every_1_5_s.machine().status().reason, Reason::kCanBadChecksum);
  Harness rarer;
  rarer.reach(SafetyState::kEngaged);
  EXPECT_NE(corrupt_every(rarer, window + 1, 5 * window), SafetyState::kFailsafe)
      << "one corrupt frame per window is the tolerated rate";
  EXPECT_EQ(rarer.machine().can_check(CanMessage::kVehicleDynamics).errors_total(), 4U);
}

TEST(FailSafe, AMessageMissingFromTheStartKeepsTheUnitOutOfReady) {
  Harness h;
  for (int i = 0; i < 50; ++i) {
    auto in = h.healthy();
    in.frames[static_cast<std::size_t>(CanMessage::kPowertrainEnergy)] = FrameReceipt{};
    EXPECT_EQ(h.step(in), SafetyState::kInit);
  }
  EXPECT_EQ(h.machine().can_check(CanMessage::kPowertrainEnergy).state(), E2eState::kNoData);
}

TEST(FailSafe, AFrameErrorWithAnotherFaultIsThatFaultAtOnce) {
  for (const auto& [trigger, reason] : {std::pair{Trigger::kCanTimeout, Reason::kCanReceiveTimeout},
                                        std::pair{Trigger::kHeartbeatLost, Reason::kPlannerHeartbeatLost},
                                        std::pair{Trigger::kActuatorFault, Reason::kVehicleActuatorFault}}) {
    Harness h;
    h.reach(SafetyState::kEngaged);
    auto in = with_trigger(h, trigger);
    in.frames[kDynamics].bad_counter = 1;
    EXPECT_EQ(h.step(in), SafetyState::kFailsafe) << to_string(reason);
    EXPECT_EQ(h.machine().status().reason, reason) << to_string(h.machine().status().reason);
  }
}

TEST(FailSafe, ACommandStampedInTheFutureIsNeverAppliedAndTheNextGoodOneIs) {
  Harness h;
  h.reach(SafetyState::kReady);
  const std::int64_t before = h.accepted_stamp();
  EXPECT_EQ(h.step(with_trigger(h, Trigger::kFuture)), SafetyState::kInit);
  EXPECT_FALSE(h.machine().status().command_accepted);
  EXPECT_EQ(h.machine().status().reason, Reason::kFutureTimestamp);
  EXPECT_EQ(h.accepted_stamp(), before);
  EXPECT_EQ(h.step(h.healthy()), SafetyState::kReady) << to_string(h.machine().status().reason);
  EXPECT_TRUE(h.machine().status().command_accepted) << "taken for out of order after the future one";
}

TEST(FailSafe, AutoEngageIsTheFirstEngagementOnlyAfterThatOnlyTheOperatorEngages) {
  Harness h(AutoEngage::kFirstOnly);
  EXPECT_EQ(h.step(h.healthy()), SafetyState::kInit) << "the CAN messages' checks need two good frames";
  EXPECT_EQ(h.step(h.healthy()), SafetyState::kReady);
  EXPECT_EQ(h.step(h.healthy()), SafetyState::kEngaged);
  EXPECT_EQ(h.machine().status().reason, Reason::kAutoEngage);
  for (const auto fault : {Trigger::kHeartbeatLost, Trigger::kDriverBrake}) {
    h.step(with_trigger(h, fault));
    ASSERT_FALSE(h.machine().has_authority());
    EXPECT_EQ(h.step(with_trigger(h, Trigger::kReset)), SafetyState::kInit);
    for (int i = 0; i < 300; ++i) EXPECT_EQ(h.step(h.healthy()), SafetyState::kReady) << "step " << i;
    EXPECT_EQ(h.step(with_trigger(h, Trigger::kEngage)), SafetyState::kEngaged);
    EXPECT_EQ(h.machine().status().reason, Reason::kEngageRequest);
  }
  Harness never(AutoEngage::kNever);
  for (int i = 0; i < 10; ++i) EXPECT_NE(never.step(never.healthy()), SafetyState::kEngaged);
}

TEST(FailSafe, EveryBoundOfTheEnvelopeIsAFaultAndTheBoundsThemselvesAreNot) {
  const SafetyLimits lim = shipped().limits;
  for (const auto& [accel, curvature, fault] :
       {std::tuple{lim.accel_min_mps2 - 0.1, 0.0, true}, std::tuple{lim.accel_max_mps2 + 0.1, 0.0, true},
        std::tuple{0.0, lim.curvature_abs_max_1pm + 0.01, true},
        std::tuple{0.0, -lim.curvature_abs_max_1pm - 0.01, true},
        std::tuple{lim.accel_min_mps2, lim.curvature_abs_max_1pm, false},
        std::tuple{lim.accel_max_mps2, -lim.curvature_abs_max_1pm, false}}) {
    const CommandSample c{accel, curvature, 1'000 * kMs, 1'000 * kMs, {}, 1, true};
    EXPECT_EQ(check_command(c, lim), fault ? Reason::kCommandOutOfEnvelope : Reason::kNone)
        << "accel " << accel << " curvature " << curvature;
  }
}

TEST(FailSafe, TheCommandSequenceAdvancesByOneUpToTheLargestStep) {
  const SafetyLimits lim = shipped().limits;
  const CommandHistory last{1'000 * kMs, 10};
  const auto check = [&](std::uint64_t sequence, const CommandHistory& history) {
    const CommandSample c{0.0, 0.0, 1'010 * kMs, 1'010 * kMs, {}, sequence, true};
    return check_command_e2e(c, 1'010 * kMs, lim, history);
  };
  EXPECT_EQ(check(11, last), Reason::kNone);
  EXPECT_EQ(check(10 + lim.command_max_delta_sequence, last), Reason::kNone);
  EXPECT_EQ(check(11 + lim.command_max_delta_sequence, last), Reason::kCommandBadSequence) << "more lost than that";
  EXPECT_EQ(check(10, last), Reason::kCommandBadSequence) << "repeated";
  EXPECT_EQ(check(3, last), Reason::kCommandBadSequence) << "a second writer, or a restarted one";
  EXPECT_EQ(check(3, CommandHistory{}), Reason::kNone) << "the first command of a stream";
}

TEST(FailSafe, APlausibleCommandFromAnotherWriterIsNeverApplied) {
  Harness h;
  h.reach(SafetyState::kEngaged);
  EXPECT_EQ(h.machine().command_check().state(), E2eState::kValid);
  const std::int64_t before = h.accepted_stamp();
  EXPECT_EQ(h.step(with_trigger(h, Trigger::kUnexpectedSource)), SafetyState::kFailsafe);
  EXPECT_FALSE(h.machine().status().command_accepted);
  EXPECT_EQ(h.accepted_stamp(), before);
  EXPECT_EQ(h.machine().command_check().state(), E2eState::kInvalid);
  EXPECT_EQ(h.machine().command_check().errors_total(), 1U);
}

TEST(FailSafe, AResetStartsANewCommandStreamForARestartedPlanner) {
  Harness h;
  h.reach(SafetyState::kFailsafe);
  h.restart_sender();  // its first commands are behind the last one accepted (4 steps of reach())
  h.step(h.healthy());
  EXPECT_EQ(h.machine().status().reason, Reason::kPlannerHeartbeatLost) << "latched: the first fault stays";
  EXPECT_EQ(h.machine().command_check().state(), E2eState::kInvalid) << "sequence numbers from 1 again";
  EXPECT_EQ(h.step(with_trigger(h, Trigger::kReset)), SafetyState::kInit);
  EXPECT_EQ(h.step(h.healthy()), SafetyState::kReady) << to_string(h.machine().status().reason);
  EXPECT_TRUE(h.machine().status().command_accepted);
}

TEST(FailSafe, WithAToleranceAWrongCommandIsDegradedAndTheLastGoodOneHeld) {
  SafetyLimits limits = shipped().limits;
  limits.command_e2e = E2eLimits{300, 1, 0, 0, 1, 1, 0};
  Harness h(AutoEngage::kNever, limits);
  h.reach(SafetyState::kEngaged);
  const std::int64_t before = h.accepted_stamp();
  EXPECT_EQ(h.step(with_trigger(h, Trigger::kStale)), SafetyState::kDegraded);
  EXPECT_EQ(h.machine().status().reason, Reason::kCommandErrorTolerated);
  EXPECT_TRUE(h.machine().has_authority());
  EXPECT_EQ(h.accepted_stamp(), before);
  EXPECT_EQ(h.step(h.healthy()), SafetyState::kDegraded) << "the error is still in the window";
  EXPECT_EQ(h.step(with_trigger(h, Trigger::kStale)), SafetyState::kFailsafe);
  EXPECT_EQ(h.machine().status().reason, Reason::kStaleTimestamp);
}

TEST(FailSafe, BeforeTheFirstCommandItsCheckHasNoDataAndTheTimeoutKeepsTheUnitInInit) {
  Harness h;
  for (int i = 0; i < 3; ++i) {
    auto in = h.healthy();
    in.command.reset();
    EXPECT_EQ(h.step(in), SafetyState::kInit);
  }
  EXPECT_EQ(h.machine().command_check().state(), E2eState::kNoData);
  EXPECT_EQ(h.step(h.healthy()), SafetyState::kReady) << "the first good command";
  EXPECT_EQ(h.machine().command_check().state(), E2eState::kValid);
}

TEST(FailSafe, WithThreeGoodCommandsToStartTheFirstTwoKeepTheUnitOutOfReady) {
  SafetyLimits limits = shipped().limits;
  limits.command_e2e = E2eLimits{300, 3, 0, 0, 0, 1, 0};
  Harness h(AutoEngage::kNever, limits);
  EXPECT_EQ(h.step(h.healthy()), SafetyState::kInit);
  EXPECT_EQ(h.step(h.healthy()), SafetyState::kInit) << "CAN checks valid, the command's not yet";
  EXPECT_EQ(h.machine().command_check().state(), E2eState::kInit);
  EXPECT_EQ(h.step(h.healthy()), SafetyState::kReady);
}

TEST(FailSafe, TheSensorsAreTrustedOnlyWithinTheReceiveTimeout) {
  Harness h;
  h.reach(SafetyState::kEngaged);
  auto in = h.healthy();
  h.step(in);
  EXPECT_TRUE(h.machine().sensors_trusted(in.now_ns));
  EXPECT_TRUE(h.machine().sensors_trusted(in.now_ns + 40 * kMs));
  EXPECT_FALSE(h.machine().sensors_trusted(in.now_ns + 60 * kMs)) << "the newest frame is past 50 ms";
}

TEST(FailSafe, TheSensorsAreNotTrustedBeforeAGoodFrameNorWithFreshFramesAfterASensorFault) {
  Harness h;
  EXPECT_FALSE(h.machine().sensors_trusted(0)) << "no frame yet";
  h.reach(SafetyState::kEngaged);
  for (int i = 0; i < 2; ++i) h.step(with_trigger(h, Trigger::kCanBadChecksum));
  ASSERT_EQ(h.state(), SafetyState::kFailsafe);
  const auto in = h.healthy();
  h.step(in);
  EXPECT_FALSE(h.machine().sensors_trusted(in.now_ns)) << "fresh frames after a corrupt stream, before a reset";
}

TEST(FailSafe, TwoMessagesMissingAtOnceAreTheFirstOnesTimeout) {
  Harness h;
  h.reach(SafetyState::kEngaged);
  h.skip(100 * kMs);
  auto in = h.healthy();
  for (const auto m : {CanMessage::kWheelSpeeds, CanMessage::kVehicleDynamics}) {
    in.frames[static_cast<std::size_t>(m)] = FrameReceipt{0, 0, 0, -1};
  }
  EXPECT_EQ(h.step(in), SafetyState::kFailsafe);
  EXPECT_EQ(h.machine().status().reason, Reason::kCanReceiveTimeout);
}

TEST(FailSafe, AResetFromManualIsRefusedWhileTheBrakeIsPressed) {
  Harness h;
  h.reach(SafetyState::kManual);
  EXPECT_EQ(h.step(with_triggers(h, {Trigger::kReset, Trigger::kDriverBrake})), SafetyState::kManual);
  EXPECT_EQ(h.step(with_trigger(h, Trigger::kReset)), SafetyState::kInit);
}

TEST(FailSafe, EngageIsRefusedWhileTheBrakeIsPressed) {
  Harness h;
  h.reach(SafetyState::kReady);
  auto in = h.healthy();
  in.engage_request = true;
  in.brake_pedal = true;
  EXPECT_EQ(h.step(in), SafetyState::kReady);
}

TEST(FailSafe, VehicleAndWheelSpeedsApartForTheWindowIsAFailsafeThatDistrustsTheFeedback) {
  Harness h;
  h.reach(SafetyState::kEngaged);
  auto apart = [&](double vehicle_mps, double wheels_mps) {
    auto in = h.healthy();
    in.vehicle_speed_mps = vehicle_mps;
    in.wheel_speed_mean_mps = wheels_mps;
    return h.step(in);
  };
  // 15 % of 20 m/s is 3 m/s: 2.5 m/s apart at speed is within the bound.
  for (int i = 0; i < 30; ++i) EXPECT_EQ(apart(20.0, 17.5), SafetyState::kEngaged);
  // 1.5 m/s apart at 8 m/s: tolerated for 100 ms (10 steps of 10 ms), then a fault.
  for (int i = 0; i < 10; ++i) EXPECT_EQ(apart(8.0, 6.5), SafetyState::kEngaged) << "step " << i;
  EXPECT_TRUE(h.machine().feedback_trusted());
  EXPECT_EQ(apart(8.0, 6.5), SafetyState::kFailsafe);
  EXPECT_EQ(h.machine().status().reason, Reason::kSpeedImplausible);
  EXPECT_TRUE(is_fault(Reason::kSpeedImplausible));
  EXPECT_FALSE(h.machine().feedback_trusted());
  auto reset = h.healthy();
  reset.reset_request = true;
  EXPECT_EQ(h.step(reset), SafetyState::kInit);
  EXPECT_TRUE(h.machine().feedback_trusted()) << "the operator's reset restores trust";
}

TEST(FailSafe, OnlySensorSideFaultsWithdrawTrustInTheFeedback) {
  for (const auto& [trigger, trusted] :
       {std::pair{Trigger::kCanTimeout, false}, std::pair{Trigger::kCanBadChecksum, false},
        std::pair{Trigger::kHeartbeatLost, true}, std::pair{Trigger::kNonFinite, true},
        std::pair{Trigger::kActuatorFault, true}}) {
    Harness h;
    h.reach(SafetyState::kDegraded);  // a second corrupt frame is then a FAILSAFE
    h.step(with_trigger(h, trigger));
    ASSERT_EQ(h.state(), SafetyState::kFailsafe) << static_cast<int>(trigger);
    EXPECT_EQ(h.machine().feedback_trusted(), trusted) << to_string(h.machine().status().reason);
  }
}

TEST(FailSafe, ABriefSpeedDisagreementResetsItsWindow) {
  Harness h;
  h.reach(SafetyState::kEngaged);
  for (int round = 0; round < 5; ++round) {
    for (int i = 0; i < 8; ++i) {
      auto in = h.healthy();
      in.vehicle_speed_mps = 8.0;
      in.wheel_speed_mean_mps = 5.0;
      EXPECT_EQ(h.step(in), SafetyState::kEngaged);
    }
    auto agree = h.healthy();
    agree.vehicle_speed_mps = 8.0;
    agree.wheel_speed_mean_mps = 8.0;
    EXPECT_EQ(h.step(agree), SafetyState::kEngaged);
  }
}

TEST(MinimalRiskManeuver, StopsWithinTheDecelerationAndJerkBoundsThenHolds) {
  const StopProfileLimits lim = shipped().stop;
  for (double a0 : {1.5, 0.0, -2.0}) {
    for (double v0 : {2.0, 8.0, 13.9}) {
      MinimalRiskManeuver mrm(lim);
      mrm.start(a0);
      double v = v0, a_prev = a0;
      const double dt = 0.01;
      double t = 0.0;
      for (; t < 30.0 && v > 0.0; t += dt) {
        const double a = mrm.step(dt, v, 0.0);
        EXPECT_GE(a, -lim.decel_mps2 - 1e-9) << "v0 " << v0 << " a0 " << a0;
        EXPECT_LE(std::fabs(a - a_prev) / dt, lim.jerk_mps3 + 1e-6) << "v0 " << v0 << " a0 " << a0 << " t " << t;
        a_prev = a;
        v = std::max(0.0, v + a * dt);
      }
      EXPECT_EQ(v, 0.0) << "did not stop: v0 " << v0;
      EXPECT_LT(t, v0 / 1.0 + 5.0);
      for (int i = 0; i < 300; ++i) a_prev = mrm.step(dt, 0.0, 0.0);
      EXPECT_NEAR(a_prev, -lim.hold_decel_mps2, 1e-9) << "standstill hold";
    }
  }
}

// A stop that starts from cruising, its sensors' last trusted speed given.
MinimalRiskManeuver open_loop_stop(const StopProfileLimits& lim, double last_trusted_speed_mps) {
  MinimalRiskManeuver mrm(lim);
  mrm.track(last_trusted_speed_mps);
  mrm.start(0.0);
  return mrm;
}

TEST(MinimalRiskManeuver, WithoutTrustedSensorsStopsOnItsOwnSpeedEstimate) {
  const StopProfileLimits lim = shipped().stop;
  MinimalRiskManeuver mrm = open_loop_stop(lim, 12.0);
  const double dt = 0.01;
  double a_prev = 0.0, t = 0.0;
  for (; t < 30.0 && mrm.speed_estimate_mps() > 0.0; t += dt) {
    const double a = mrm.step_open_loop(dt);
    EXPECT_GE(a, -lim.decel_mps2 - 1e-9);
    EXPECT_LE(std::fabs(a - a_prev) / dt, lim.jerk_mps3 + 1e-6) << "t " << t;
    a_prev = a;
  }
  EXPECT_EQ(mrm.speed_estimate_mps(), 0.0);
  // 12 m/s at 3 m/s^2 is 4 s, plus the jerk-limited ramps in and out.
  EXPECT_GT(t, 4.0);
  EXPECT_LT(t, 6.0);
  for (int k = 0; k < 200; ++k) a_prev = mrm.step_open_loop(dt);
  EXPECT_NEAR(a_prev, -lim.decel_mps2, 1e-9) << "holds at the stop's deceleration: its standstill is an estimate";
}

// The drill can_stuck_vehicle_speed: the speed stuck at 10 m/s while the drive took the car to 14 m/s.
TEST(MinimalRiskManeuver, WithoutTrustedSensorsALowLastSpeedStillStopsTheVehicleAtTheStopsDeceleration) {
  const StopProfileLimits lim = shipped().stop;
  MinimalRiskManeuver mrm = open_loop_stop(lim, 10.0);
  const double dt = 0.01;
  double true_speed_mps = 14.0, t = 0.0;
  for (; t < 30.0 && true_speed_mps > 0.0; t += dt) {
    true_speed_mps = std::max(0.0, true_speed_mps + mrm.step_open_loop(dt) * dt);
  }
  EXPECT_EQ(true_speed_mps, 0.0);
  // 14 m/s at 3 m/s^2 is 4.7 s, plus the jerk-limited ramp in (0.6 s); at the standstill hold's
  // 1 m/s^2 once the estimate reached zero (after 3.9 s) it took over 8 s.
  EXPECT_LT(t, 14.0 / lim.decel_mps2 + lim.decel_mps2 / lim.jerk_mps3 + 0.1);
}

namespace {

struct StopEnd {
  double offset_m;
  double max_lateral_accel_mps2;
};

// A minimal-risk stop from `place` at v0 on a straight road: the stop's
// deceleration profile, and a kinematic car whose curvature follows the
// command at the steering's rate limit (0.5 rad/s of road-wheel angle over a
// 2.7 m wheelbase).
StopEnd stop_from(const LanePlace& place, double v0_mps) {
  MinimalRiskManeuver brake{shipped().stop};
  MinimalRiskSteering steer{shipped().lane_hold};
  brake.start(0.0);
  steer.start(place);
  const double dt = 0.01, kappa_rate = 0.5 / 2.7;
  double v = v0_mps, y = place.offset_m, psi = place.heading_error_rad, kappa = 0.0, yaw_rate = 0.0, worst = 0.0;
  double a_prev = 0.0;
  for (double t = 0.0; t < 30.0 && v > 0.0; t += dt) {
    const double wanted = steer.step(dt, v, yaw_rate);
    kappa += std::clamp(wanted - kappa, -kappa_rate * dt, kappa_rate * dt);
    const double a = brake.step(dt, v, steer.place().offset_m);
    EXPECT_LE(std::fabs(a - a_prev) / dt, shipped().stop.jerk_mps3 + 1e-6) << "t " << t;
    a_prev = a;
    v = std::max(0.0, v + a * dt);
    yaw_rate = v * kappa;
    psi += yaw_rate * dt;
    y += v * std::sin(psi) * dt;
    worst = std::max(worst, std::fabs(v * v * kappa));
  }
  return {y, worst};
}

}  // namespace

TEST(MinimalRiskSteering, TheStopEndsWithinHalfAMetreOfItsLanesCentre) {
  // The places a planner gives: the car in the lane it will be in a second on (a lane change's target once
  // it is committed to it), so heading out by at most what a second's travel keeps inside the lane.
  int cases = 0;
  for (const double v0 : {5.0, 10.0, 13.9}) {
    for (const double offset_m : {-1.7, -1.0, 0.0, 0.8, 1.7}) {
      for (const double heading_rad : {-0.25, -0.1, 0.0, 0.1, 0.25}) {
        if (std::fabs(offset_m + v0 * std::sin(heading_rad)) > 1.75) continue;
        const auto end = stop_from({offset_m, heading_rad, 0.0}, v0);
        EXPECT_LE(std::fabs(end.offset_m), 0.5) << v0 << " m/s from " << offset_m << " m, " << heading_rad << " rad";
        EXPECT_LE(end.max_lateral_accel_mps2, shipped().lane_hold.lateral_accel_max_mps2 + 0.05);
        ++cases;
      }
    }
  }
  EXPECT_GT(cases, 40);
}

TEST(MinimalRiskSteering, AtStandstillTheWheelIsHeldStraight) {
  const auto limits = shipped().lane_hold;
  MinimalRiskSteering steer{limits};
  steer.start({1.0, 0.1, 0.0});
  EXPECT_NE(steer.step(0.01, 5.0, 0.0), 0.0) << "moving, it steers back toward the centre";
  EXPECT_EQ(steer.step(0.01, 0.5 * limits.standstill_speed_mps, 0.0), 0.0) << "standing, it holds the wheel";
  EXPECT_NE(steer.step(0.01, limits.standstill_speed_mps, 0.0), 0.0) << "at the threshold it still moves";
}

TEST(MinimalRiskSteering, WithoutATrustedYawRateTheWheelIsHeldStraightAndThePlaceKept) {
  MinimalRiskSteering steer{shipped().lane_hold};
  steer.start({1.0, 0.1, 0.0});
  EXPECT_EQ(steer.step(0.01, 10.0, std::nullopt), 0.0);
  EXPECT_EQ(steer.place().offset_m, 1.0) << "no dead reckoning on untrusted frames";
  EXPECT_EQ(steer.place().heading_error_rad, 0.1);
}

TEST(MinimalRiskSteering, ItDeadReckonsItsPlaceFromSpeedAndYawRate) {
  MinimalRiskSteering steer{shipped().lane_hold};
  steer.start({0.0, 0.0, 0.0});
  for (int k = 0; k < 100; ++k) steer.step(0.01, 10.0, 0.1);  // 1 s turning left at 0.1 rad/s
  EXPECT_NEAR(steer.place().heading_error_rad, 0.1, 1e-9);
  EXPECT_NEAR(steer.place().offset_m, 10.0 * (1.0 - std::cos(0.1)) / 0.1, 0.01);
  EXPECT_LT(steer.step(0.01, 10.0, 0.0), 0.0) << "left of the centre, heading left: it steers right";
  MinimalRiskSteering curve{shipped().lane_hold};
  curve.start({0.0, 0.0, 0.01});
  for (int k = 0; k < 100; ++k)
    EXPECT_NEAR(curve.step(0.01, 10.0, 0.1), 0.01, 1e-9) << "on a curve it follows the road";
}
