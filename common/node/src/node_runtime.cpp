#include "vil/node/node_runtime.hpp"

#include <cmath>

#include "vil/log/log.hpp"

namespace vil::node {

namespace {

std::int64_t period_ns_from_rate(double rate_hz) {
  return static_cast<std::int64_t>(std::llround(1e9 / rate_hz));
}

}  // namespace

void NodeRuntime::request_finish() {
  if (options_.mode == TimeMode::kLockstep && options_.time_master) {
    finish_requested_ = true;
  } else {
    request_stop();
  }
}

NodeRuntime::NodeRuntime(RuntimeOptions options) : options_(std::move(options)) {}

NodeRuntime::~NodeRuntime() = default;

namespace {

dds::ParticipantOptions participant_options_of(const RuntimeOptions& options) {
  dds::ParticipantOptions participant_options;
  participant_options.process = options.process;
  participant_options.domain_id = options.domain_id;
  participant_options.qos_file = options.qos_file;
  if (options.transport != "default") {
    participant_options.participant_profile = "participant/" + options.transport;
  }
  participant_options.drop_data_percent = options.dds_drop_percent;
  participant_options.security_dir = options.security_dir;
  participant_options.reader_deadlines = options.mode == TimeMode::kRealtime;
  return participant_options;
}

}  // namespace

core::Status NodeRuntime::check(const RuntimeOptions& options) {
  return dds::Participant::check(participant_options_of(options));
}

core::Result<std::unique_ptr<NodeRuntime>> NodeRuntime::create(RuntimeOptions options) {
  if (options.check_config_only) {
    // A process that takes --check-config must stop before its runtime (run_node, check_config_exit).
    return core::make_error(options.process + ": --check-config reached the runtime; nothing was started");
  }
  std::unique_ptr<NodeRuntime> self(new NodeRuntime(std::move(options)));
  if (self->options_.mode == TimeMode::kLockstep) {
    auto lockstep = std::make_unique<core::LockstepClock>();
    self->lockstep_clock_ = lockstep.get();
    self->clock_ = std::move(lockstep);
  } else {
    self->clock_ = std::make_unique<core::SteadyClock>();
  }
  const dds::ParticipantOptions participant_options = participant_options_of(self->options_);
  if (!participant_options.security_dir.empty()) {
    spdlog::info("DDS Security: authenticated as {} with the PKI in {}", participant_options.process,
                 participant_options.security_dir);
  }
  if (participant_options.drop_data_percent > 0) {
    spdlog::warn("drill: {} % of this process's outgoing DDS data is dropped (test UDPv4 transport)",
                 participant_options.drop_data_percent);
  }
  for (const auto& warning : apply_realtime_settings(self->options_.realtime)) {
    spdlog::warn("{}", warning);
  }
  if (self->options_.realtime.scheduler != RealtimeSettings::Scheduler::kOther) {
    spdlog::info("realtime: running {}", scheduler_in_effect());
  }
  auto participant = dds::Participant::create(participant_options, *self->clock_);
  if (!participant) {
    return participant.error();
  }
  self->participant_ = std::move(participant.value());
  if (auto wired = self->wire(); !wired) {
    return wired.error();
  }
  return self;
}

core::Status NodeRuntime::wire() {
  auto hb_writer = participant_->writer<msg::Heartbeat>(dds::topic::kHeartbeat);
  if (!hb_writer) {
    return hb_writer.error();
  }
  heartbeat_writer_ = hb_writer.value();
  heartbeat_.process(options_.process);
  heartbeat_.state(msg::HEALTH_STARTING);
  auto hb_reader = options_.heartbeats_from_peers_only
                       ? participant_->peer_reader<msg::Heartbeat>(dds::topic::kHeartbeat, heartbeat_peers())
                       : participant_->reader<msg::Heartbeat>(dds::topic::kHeartbeat);
  if (!hb_reader) {
    return hb_reader.error();
  }
  hb_reader.value().on_message([this](const msg::Heartbeat& hb, const dds::SampleMeta& meta) {
    for (const auto& fn : heartbeat_callbacks_) {
      fn(hb, meta.receive_ns);
    }
  });
  // Real time: the heartbeat goes out heartbeat_phase_s into its period, not
  // at the period start where the control loops publish (lockstep: in the
  // tick, as every task).
  const std::int64_t heartbeat_phase_ns =
      options_.mode == TimeMode::kRealtime ? core::s_to_ns(options_.heartbeat_phase_s) : 0;
  add_periodic(
      "heartbeat", options_.heartbeat_rate_hz, [this](std::int64_t now_ns) { publish_heartbeat(now_ns); },
      heartbeat_phase_ns);
  if (options_.mode != TimeMode::kLockstep) {
    return core::Ok{};
  }
  return options_.time_master ? wire_lockstep_master() : wire_lockstep_follower();
}

void NodeRuntime::add_periodic(std::string name, double rate_hz, std::function<void(std::int64_t)> fn,
                               std::int64_t phase_ns, std::string thread) {
  const std::int64_t period = period_ns_from_rate(rate_hz);
  tasks_.push_back(Task{std::move(name), core::PeriodicSchedule(period, phase_ns), phase_ns, std::move(thread),
                        metrics::LoopTiming(period), std::move(fn)});
}

void NodeRuntime::delay_main_thread_tasks(std::int64_t delay_ns) {
  for (auto& task : tasks_) {
    if (task.thread.empty()) task.schedule.delay(delay_ns);
  }
}

int NodeRuntime::run() {
  spdlog::info("running in {} mode on domain {}", to_string(options_.mode), options_.domain_id);
  const std::int64_t run_start_ns = clock_->now_ns();
  const bool lockstep = options_.mode == TimeMode::kLockstep;
  for (const auto& reader : participant_->readers()) {
    inbound_.push_back(std::make_unique<InboundTopic>(*reader));
    inbound_.back()->measure_latency_from(run_start_ns);
    inbound_.back()->set_gated(lockstep && reader.get() != protocol_reader_);
  }
  for (LockstepLink* link : links_) {
    link->set_gated(lockstep);
  }
  int code = 0;
  if (options_.mode == TimeMode::kRealtime) {
    code = run_realtime();
  } else {
    code = options_.time_master ? run_lockstep_master() : run_lockstep_follower();
  }
  print_summary();
  write_metrics();
  if (code == 0 && !peers_ever_matched_ && !participant_->writers_matched(options_.run_processes, nullptr)) {
    std::string missing;
    (void)participant_->writers_matched(options_.run_processes, &missing);
    spdlog::error("never matched the peers of this run ({}): {}", join_names(options_.run_processes), missing);
    return kExitPeersNeverMatched;
  }
  return code;
}

}  // namespace vil::node
