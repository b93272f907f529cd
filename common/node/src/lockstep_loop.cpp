// The node runtime's lockstep mode: carries the protocol of vil::lockstep
// over clock/tick and clock/ack, and waits on DDS and the lockstep links.
#include <algorithm>
#include <string_view>

#include "vil/log/log.hpp"
#include "vil/node/node_runtime.hpp"

namespace vil::node {

static_assert(std::string_view(lockstep::kAckTopic) == dds::topic::kClockAck,
              "the protocol's acks travel on clock/ack");

namespace {

constexpr std::int64_t kLinkPollNs = 200'000;

lockstep::SampleRef from_msg(const msg::SampleRef& ref) {
  return lockstep::SampleRef{ref.topic(), ref.source(), ref.sequence_number()};
}

lockstep::Manifest from_msg(const std::vector<msg::SampleRef>& refs) {
  lockstep::Manifest out;
  out.reserve(refs.size());
  for (const auto& r : refs) out.push_back(from_msg(r));
  return out;
}

void to_msg(const lockstep::Manifest& refs, std::vector<msg::SampleRef>& out) {
  out.resize(refs.size());
  for (std::size_t i = 0; i < refs.size(); ++i) {
    out[i].topic(refs[i].topic);
    out[i].source(refs[i].source);
    out[i].sequence_number(refs[i].sequence_number);
  }
}

lockstep::Tick from_msg(const msg::ClockTick& m) {
  return lockstep::Tick{m.tick(), m.sim_time_ns(), m.step_ns(), from_msg(m.manifest()), m.final_tick(), m.working()};
}

void to_msg(const lockstep::Tick& t, msg::ClockTick& m) {
  m.tick(t.tick);
  m.sim_time_ns(t.sim_time_ns);
  m.step_ns(t.step_ns);
  to_msg(t.manifest, m.manifest());
  m.final_tick(t.final_tick);
  m.working(t.working);
}

}  // namespace

// The process's answer to the protocol: what its readers and links hold.
class NodeRuntime::Holdings final : public lockstep::Holdings {
 public:
  explicit Holdings(const NodeRuntime& node) : node_(node) {}
  bool holds(const lockstep::SampleRef& ref) const override {
    for (const LockstepLink* link : node_.links_) {
      if (ref.topic == link->manifest_topic() && link->received() < ref.sequence_number) return false;
    }
    // Every reader of the topic must hold the sample (the recorder has two on some topics).
    for (const auto& inbound : node_.inbound_) {
      if (inbound->topic() == ref.topic && !inbound->reader().filtered() &&
          inbound->last_sequence_from(ref.source) < ref.sequence_number) {
        return false;
      }
    }
    return true;
  }
  bool matched(std::string& missing) const override { return node_.endpoints_matched(&missing); }

 private:
  const NodeRuntime& node_;
};

core::Status NodeRuntime::wire_lockstep_master() {
  auto tick_writer = participant_->writer<msg::ClockTick>(dds::topic::kClockTick);
  auto ack_reader = participant_->reader<msg::ClockAck>(dds::topic::kClockAck);
  if (!tick_writer || !ack_reader) {
    return core::make_error(!tick_writer ? tick_writer.error().message : ack_reader.error().message);
  }
  tick_writer_ = tick_writer.value();
  protocol_reader_ = &ack_reader.value().base();
  const std::uint64_t last_working_tick =
      options_.duration_s > 0 ? static_cast<std::uint64_t>(std::llround(options_.duration_s / options_.step_s))
                              : UINT64_MAX - 1;
  master_ = std::make_unique<lockstep::Master>(options_.process, options_.run_processes, last_working_tick);
  ack_reader.value().on_message([this](const msg::ClockAck& ack, const dds::SampleMeta&) {
    master_->on_ack(lockstep::Ack{ack.header().source(), ack.header().sequence_number(), ack.tick(),
                                  from_msg(ack.published()), ack.next_tick()});
  });
  return core::Ok{};
}

core::Status NodeRuntime::wire_lockstep_follower() {
  std::optional<dds::ReaderFilter> only_working_ticks;
  if (!options_.receive_every_tick)
    only_working_ticks = dds::ReaderFilter{dds::kWorkingProcessFilter, options_.process};
  auto tick_reader = participant_->reader<msg::ClockTick>(dds::topic::kClockTick, only_working_ticks);
  auto ack_writer = participant_->writer<msg::ClockAck>(dds::topic::kClockAck);
  if (!tick_reader || !ack_writer) {
    return core::make_error(!tick_reader ? tick_reader.error().message : ack_writer.error().message);
  }
  ack_writer_ = ack_writer.value();
  protocol_reader_ = &tick_reader.value().base();
  follower_ = std::make_unique<lockstep::Follower>(options_.process);
  tick_reader.value().on_message(
      [this](const msg::ClockTick& tick, const dds::SampleMeta&) { follower_->on_tick(from_msg(tick)); });
  return core::Ok{};
}

bool NodeRuntime::wait_until(const std::function<bool()>& done, double timeout_s,
                             const std::function<std::string()>& what, WakeOn wake_on) {
  const core::SteadyClock wall;
  const std::int64_t deadline = wall.now_ns() + core::s_to_ns(timeout_s);
  while (!done()) {
    if (stop_requested()) {
      return false;
    }
    if (wall.now_ns() > deadline) {
      spdlog::error("lockstep: gave up after {:.1f} s: {}", timeout_s, what());
      return false;
    }
    if (wake_on == WakeOn::kProtocolSample) {
      participant_->wait_for(*protocol_reader_, kWaitSliceNs / 4);
    } else {
      participant_->wait(wake_on == WakeOn::kAnySampleOrLinkFrame && !links_.empty() ? kLinkPollNs : kWaitSliceNs / 4);
    }
    participant_->drain_readers();
    poll_links();
  }
  return true;
}

void NodeRuntime::release(const lockstep::Manifest& manifest) {
  for (const auto& inbound : inbound_) {
    if (inbound->gated()) {
      inbound->release(manifest, clock_->now_ns());
    }
  }
  for (LockstepLink* link : links_) {
    for (const auto& ref : manifest) {
      if (ref.topic == link->manifest_topic() && ref.source != options_.process) {
        link->release_up_to(ref.sequence_number);
      }
    }
  }
}

lockstep::Manifest NodeRuntime::take_own_publications() {
  lockstep::Manifest refs;
  participant_->publications().for_each([&](const dds::TopicSpec& spec, std::uint64_t seq) {
    refs.push_back(lockstep::SampleRef{std::string(spec.name), options_.process, seq});
  });
  participant_->publications().clear();
  for (const LockstepLink* link : links_) {
    refs.push_back(lockstep::SampleRef{link->manifest_topic(), options_.process, link->sent()});
  }
  return refs;
}

// A process works on the ticks in which one of its tasks is due; the ticks
// between, it skips: its samples wait in their readers, and the next tick's
// watermarks release them all. A process with a link works on every tick,
// so that its frames are taken in the tick they arrive.
lockstep::WorkPlan NodeRuntime::work_plan() const {
  lockstep::WorkPlan plan;
  plan.every_tick = !links_.empty();
  for (const auto& task : tasks_) {
    const std::int64_t due = task.schedule.next_due_ns();
    plan.next_due_ns = plan.next_due_ns ? std::min(*plan.next_due_ns, due) : due;
  }
  return plan;
}

void NodeRuntime::poll_links() {
  for (LockstepLink* link : links_) {
    link->poll();
  }
}

// Both ways: a writer's first samples reach a reader only once each has
// matched the other, and a sample the reader missed meanwhile is repaired
// only at the writer's next heartbeat, by when a KEEP_LAST history may
// have dropped it (a follower skipping ticks would not notice).
bool NodeRuntime::endpoints_matched(std::string* missing) const {
  return participant_->writers_matched(options_.run_processes, missing) &&
         participant_->readers_matched(options_.run_processes, missing);
}

int NodeRuntime::run_lockstep_master() {
  const Holdings holdings(*this);
  const auto missing_acks = [&] {
    return "tick " + std::to_string(master_->awaited_tick()) + " not acknowledged by " + join_names(master_->late());
  };
  const auto all_acked = [&] { return master_->all_acked(); };
  // Tick 0 is the start-up handshake: a process acknowledges it once its
  // writers have matched their readers and its readers their writers, so no
  // sample of the run is lost.
  msg::ClockTick tick;
  to_msg(master_->handshake(), tick);
  tick_writer_->publish(tick);
  std::string unmatched;
  const bool ready =
      wait_until([&] { return master_->all_acked() && endpoints_matched(&unmatched); }, options_.discovery_timeout_s,
                 [&] { return master_->all_acked() ? "own " + unmatched : missing_acks(); }, WakeOn::kAnySample);
  if (!ready) {
    return stop_requested() ? 0 : kExitPeersNeverMatched;
  }
  set_health(msg::HEALTH_OK, "");
  participant_->publications().clear();
  const std::int64_t step = core::s_to_ns(options_.step_s);
  std::string waiting;
  for (std::uint64_t k = 1;; ++k) {
    const auto t = static_cast<std::int64_t>(k) * step;
    lockstep_clock_->set_ns(t);
    const auto holds_required = [&] {
      const lockstep::SampleRef* missing = lockstep::first_missing(master_->required(), options_.process, holdings);
      if (missing != nullptr) waiting = lockstep::describe(*missing);
      return missing == nullptr;
    };
    if (!wait_until(
            holds_required, options_.lockstep_timeout_s,
            [&] { return "tick " + std::to_string(k) + ": waiting for " + waiting; }, WakeOn::kAnySampleOrLinkFrame)) {
      return stop_requested() ? 0 : kExitLockstepFailed;
    }
    release(master_->required());
    if (master_->works_on(k)) {
      run_due_tasks(t);
    }
    if (stop_requested() || finish_requested_) master_->finish_after(k);
    const lockstep::Tick& next = master_->make_tick(k, t, step, take_own_publications());
    to_msg(next, tick);
    tick_writer_->publish(tick);
    participant_->publications().clear();
    if (!wait_until(all_acked, options_.lockstep_timeout_s, missing_acks, WakeOn::kProtocolSample)) {
      return kExitLockstepFailed;
    }
    ticks_completed_ = k;
    if (next.final_tick) {
      break;
    }
  }
  spdlog::info("lockstep: {} ticks completed, simulated {:.3f} s", ticks_completed_,
               core::ns_to_s(static_cast<std::int64_t>(ticks_completed_ - 1) * step));
  return 0;
}

int NodeRuntime::run_lockstep_follower() {
  const Holdings holdings(*this);
  const core::SteadyClock wall;
  std::int64_t last_progress = wall.now_ns();
  msg::ClockAck ack_msg;
  while (!stop_requested()) {
    // Between ticks only a tick wakes the wait. While a tick is held for its
    // manifest, any sample does, and link frames (not in the DDS wait set)
    // are polled for at 200 us.
    if (!follower_->has_pending()) {
      participant_->wait_for(*protocol_reader_, kWaitSliceNs);
    } else {
      participant_->wait(!links_.empty() ? kLinkPollNs : kWaitSliceNs);
    }
    participant_->drain_readers();
    poll_links();
    const double idle_s = core::ns_to_s(wall.now_ns() - last_progress);
    if (!follower_->has_pending()) {
      if (idle_s > options_.lockstep_timeout_s + options_.discovery_timeout_s) {
        spdlog::error("lockstep: no clock tick from the time master for {:.1f} s", idle_s);
        return kExitLockstepFailed;
      }
      continue;
    }
    const bool handshake = follower_->pending().tick == 0;
    const auto step = follower_->step(holdings);
    if (step.action == lockstep::Follower::Action::kSkip) {
      ticks_completed_ = follower_->ticks_completed();
      last_progress = wall.now_ns();
      continue;
    }
    if (step.action == lockstep::Follower::Action::kWait) {
      if (idle_s > (handshake ? options_.discovery_timeout_s : options_.lockstep_timeout_s)) {
        spdlog::error("lockstep: tick {}: gave up waiting for {}", follower_->pending().tick, step.waiting_for);
        return kExitLockstepFailed;
      }
      continue;
    }
    const lockstep::Tick& tick = follower_->pending();
    const bool final_tick = tick.final_tick;
    if (!handshake) {
      lockstep_clock_->set_ns(tick.sim_time_ns);
      release(tick.manifest);
      if (!final_tick) {
        heartbeat_.state(msg::HEALTH_OK);
        run_due_tasks(tick.sim_time_ns);
      }
    }
    const lockstep::Ack ack = follower_->acknowledge(take_own_publications(), work_plan());
    ack_msg.tick(ack.tick);
    to_msg(ack.published, ack_msg.published());
    ack_msg.next_tick(ack.next_tick);
    ack_writer_->publish(ack_msg);
    participant_->publications().clear();
    ticks_completed_ = follower_->ticks_completed();
    last_progress = wall.now_ns();
    if (final_tick) {
      spdlog::info("lockstep: final tick {} acknowledged", ticks_completed_);
      return 0;
    }
  }
  return 0;
}

}  // namespace vil::node
