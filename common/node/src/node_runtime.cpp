#include "vil/node/node_runtime.hpp"

#include <pthread.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <fstream>
#include <thread>
#include <tuple>

#include "vil/core/lockstep_watermarks.hpp"
#include "vil/log/log.hpp"

namespace vil::node {

namespace {

std::atomic<bool> g_stop{false};

extern "C" void on_stop_signal(int /*signal*/) {
  g_stop.store(true);
}

constexpr std::int64_t kWaitSliceNs = 20'000'000;  // bounds the reaction to a stop request

std::int64_t period_ns_from_rate(double rate_hz) {
  return static_cast<std::int64_t>(std::llround(1e9 / rate_hz));
}

}  // namespace

void install_stop_signal_handlers() {
  struct sigaction action {};
  action.sa_handler = on_stop_signal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

bool stop_requested() {
  return g_stop.load();
}

void request_stop() {
  g_stop.store(true);
}

void NodeRuntime::request_finish() {
  if (options_.mode == TimeMode::kLockstep && options_.time_master) {
    finish_requested_ = true;
  } else {
    request_stop();
  }
}

std::optional<TimeMode> parse_time_mode(const std::string& text) {
  if (text == "realtime") {
    return TimeMode::kRealtime;
  }
  if (text == "lockstep") {
    return TimeMode::kLockstep;
  }
  return std::nullopt;
}

const char* to_string(TimeMode mode) {
  return mode == TimeMode::kRealtime ? "realtime" : "lockstep";
}

void read_runtime_section(config::ConfigReader& runtime, RuntimeOptions& options) {
  options.heartbeat_rate_hz = runtime.number("heartbeat_rate_hz", 0.1, 100.0);
  if (runtime.has("heartbeat_phase_s")) {
    options.heartbeat_phase_s = runtime.number("heartbeat_phase_s", 0.0, 0.999 / options.heartbeat_rate_hz);
  }
  options.lockstep_timeout_s = runtime.number("lockstep_timeout_s", 0.1, 600.0);
  options.discovery_timeout_s = runtime.number("discovery_timeout_s", 0.1, 600.0);
  const std::string qos = runtime.text("qos_file");
  options.qos_file = qos.empty() || qos.front() == '/' ? qos : std::string(VIL_DEPLOY_DIR) + "/" + qos;
  options.realtime = read_realtime_section(runtime);
  if (runtime.has("transport")) {
    options.transport = runtime.choice("transport", {"default", "shm", "udp"});
  }
  if (runtime.has("period_grid_s")) {
    options.period_grid_s = runtime.number("period_grid_s", 0.0, 10.0);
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
  if (options_.time_master) {
    auto tick_writer = participant_->writer<msg::ClockTick>(dds::topic::kClockTick);
    auto ack_reader = participant_->reader<msg::ClockAck>(dds::topic::kClockAck);
    if (!tick_writer || !ack_reader) {
      return core::make_error(!tick_writer ? tick_writer.error().message : ack_reader.error().message);
    }
    tick_writer_ = tick_writer.value();
    protocol_reader_ = &ack_reader.value().base();
    ack_reader.value().on_message([this](const msg::ClockAck& ack, const dds::SampleMeta&) {
      if (ack.tick() != awaited_ack_tick_ ||
          std::find(acked_by_.begin(), acked_by_.end(), ack.header().source()) != acked_by_.end()) {
        return;
      }
      acked_by_.push_back(ack.header().source());
      auto peer = std::find_if(next_tick_of_peer_.begin(), next_tick_of_peer_.end(),
                               [&](const auto& entry) { return entry.first == ack.header().source(); });
      if (peer == next_tick_of_peer_.end()) {
        next_tick_of_peer_.emplace_back(ack.header().source(), ack.next_tick());
      } else {
        peer->second = ack.next_tick();
      }
      peer_refs_.insert(peer_refs_.end(), ack.published().begin(), ack.published().end());
      // The ack itself is listed too, so a recorder holds every ack but those of the closing tick.
      msg::SampleRef self_ref;
      self_ref.topic(std::string(dds::topic::kClockAck));
      self_ref.source(ack.header().source());
      self_ref.sequence_number(ack.header().sequence_number());
      peer_refs_.push_back(std::move(self_ref));
    });
    return core::Ok{};
  }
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
  tick_reader.value().on_message([this](const msg::ClockTick& tick, const dds::SampleMeta&) {
    const bool already_done = acked_any_ && tick.tick() <= ticks_completed_;
    if (!already_done && (!pending_tick_ || tick.tick() > pending_tick_->tick())) {
      pending_tick_ = tick;
    }
  });
  return core::Ok{};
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

void NodeRuntime::add_counter(std::string name, const std::uint64_t* value) {
  msg::Counter c;
  c.name(name);
  heartbeat_.counters().push_back(std::move(c));
  counters_.emplace_back(std::move(name), value);
}

void NodeRuntime::set_health(msg::HealthState state, std::string detail) {
  heartbeat_.state(state);
  if (heartbeat_.detail() != detail) {
    heartbeat_.detail(std::move(detail));
  }
}

// Every process of the project and of this run: a process that joins a run
// it is not part of (a recorder, the SPaT ingest) is still heard.
std::vector<std::string> NodeRuntime::heartbeat_peers() const {
  std::vector<std::string> peers(std::begin(dds::process::kAll), std::end(dds::process::kAll));
  for (const auto& process : options_.run_processes) {
    if (std::find(peers.begin(), peers.end(), process) == peers.end()) peers.push_back(process);
  }
  return peers;
}

void NodeRuntime::publish_heartbeat(std::int64_t /*now_ns*/) {
  heartbeat_.peers_matched(participant_->writers_matched(options_.run_processes, nullptr));
  for (std::size_t i = 0; i < counters_.size(); ++i) heartbeat_.counters()[i].value(*counters_[i].second);
  peers_ever_matched_ = peers_ever_matched_ || heartbeat_.peers_matched();
  heartbeat_writer_->publish(heartbeat_);
}

void NodeRuntime::run_due_tasks(std::int64_t now_ns, const std::string* thread) {
  for (auto& task : tasks_) {
    if ((thread != nullptr && task.thread != *thread) || !task.schedule.is_due(now_ns)) {
      continue;
    }
    task.timing.on_iteration(task.schedule.next_due_ns(), now_ns);
    task.fn(now_ns);
    task.schedule.mark_run(now_ns);
  }
}

bool NodeRuntime::manifest_satisfied(const std::vector<msg::SampleRef>& manifest, std::string* waiting_for) const {
  for (const auto& ref : manifest) {
    if (ref.source() == options_.process) {
      continue;
    }
    for (const CanChannel* channel : can_channels_) {
      if (ref.topic() == channel->manifest_topic() && channel->received() < ref.sequence_number()) {
        if (waiting_for != nullptr) {
          *waiting_for = ref.topic() + " frame " + std::to_string(ref.sequence_number()) + " from " + ref.source();
        }
        return false;
      }
    }
    // Every reader of the topic must hold the sample (the recorder has two on some topics).
    for (const auto& reader : participant_->readers()) {
      if (reader->spec().name == ref.topic() && !reader->filtered() &&
          reader->last_sequence_from(ref.source()) < ref.sequence_number()) {
        if (waiting_for != nullptr) {
          *waiting_for = ref.topic() + " #" + std::to_string(ref.sequence_number()) + " from " + ref.source();
        }
        return false;
      }
    }
  }
  return true;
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
      participant_->wait(wake_on == WakeOn::kAnySampleOrCanFrame && !can_channels_.empty() ? 200'000
                                                                                           : kWaitSliceNs / 4);
    }
    participant_->drain_readers();
    poll_can();
  }
  return true;
}

void NodeRuntime::release(const std::vector<msg::SampleRef>& manifest) {
  for (const auto& reader : participant_->readers()) {
    if (reader->gated()) {
      reader->release(manifest);
    }
  }
  for (CanChannel* channel : can_channels_) {
    for (const auto& ref : manifest) {
      if (ref.topic() == channel->manifest_topic() && ref.source() != options_.process) {
        channel->release_up_to(ref.sequence_number());
      }
    }
  }
}

void NodeRuntime::append_own_refs(std::vector<msg::SampleRef>& refs) {
  participant_->publications().for_each([&](const dds::TopicSpec& spec, std::uint64_t seq) {
    msg::SampleRef ref;
    ref.topic(std::string(spec.name));
    ref.source(options_.process);
    ref.sequence_number(seq);
    refs.push_back(std::move(ref));
  });
  participant_->publications().clear();
  for (const CanChannel* channel : can_channels_) {
    msg::SampleRef ref;
    ref.topic(channel->manifest_topic());
    ref.source(options_.process);
    ref.sequence_number(channel->sent());
    refs.push_back(std::move(ref));
  }
}

void NodeRuntime::poll_can() {
  for (CanChannel* channel : can_channels_) {
    channel->poll();
  }
}

int NodeRuntime::run() {
  spdlog::info("running in {} mode on domain {}", to_string(options_.mode), options_.domain_id);
  if (options_.mode == TimeMode::kLockstep) {
    for (const auto& reader : participant_->readers()) {
      reader->set_gated(reader.get() != protocol_reader_);
    }
    for (CanChannel* channel : can_channels_) {
      channel->set_gated(true);
    }
  }
  const std::int64_t run_start_ns = clock_->now_ns();
  for (const auto& reader : participant_->readers()) {
    reader->measure_latency_from(run_start_ns);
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

std::string join_names(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) {
    out += (out.empty() ? "" : ",") + n;
  }
  return out;
}

int NodeRuntime::run_realtime() {
  const std::int64_t start = core::align_up_ns(clock_->now_ns(), core::s_to_ns(options_.period_grid_s));
  for (auto& task : tasks_) {
    task.schedule = core::PeriodicSchedule(task.schedule.period_ns(), start + task.phase_ns);
  }
  set_health(msg::HEALTH_OK, "");
  const std::int64_t duration = core::s_to_ns(options_.duration_s);
  std::vector<std::thread> task_threads;
  std::vector<std::string> thread_names;
  for (const auto& task : tasks_) {
    if (!task.thread.empty() &&
        std::find(thread_names.begin(), thread_names.end(), task.thread) == thread_names.end()) {
      thread_names.push_back(task.thread);
    }
  }
  task_threads_stop_ = false;
  for (const auto& name : thread_names) {
    task_threads.emplace_back([this, &name, start, duration] { run_task_thread(name, start, duration); });
  }
  const std::string main_thread;
  while (!stop_requested()) {
    const std::int64_t now = clock_->now_ns();
    if (duration > 0 && now - start >= duration) {
      break;
    }
    run_due_tasks(now, &main_thread);
    const std::int64_t timeout = next_due_ns(now, main_thread) - clock_->now_ns();
    if (timeout > 0) {
      participant_->wait(timeout);
    }
    participant_->drain_readers();
  }
  task_threads_stop_ = true;
  for (auto& t : task_threads) t.join();
  return 0;
}

std::int64_t NodeRuntime::next_due_ns(std::int64_t now_ns, const std::string& thread) const {
  std::int64_t next = now_ns + kWaitSliceNs;
  for (const auto& task : tasks_) {
    if (task.thread == thread) next = std::min(next, task.schedule.next_due_ns());
  }
  return next;
}

void NodeRuntime::run_task_thread(const std::string& thread, std::int64_t start_ns, std::int64_t duration_ns) {
  (void)pthread_setname_np(pthread_self(), thread.substr(0, 15).c_str());  // the kernel's limit: 15 characters
  while (!stop_requested() && !task_threads_stop_) {
    const std::int64_t now = clock_->now_ns();
    if (duration_ns > 0 && now - start_ns >= duration_ns) {
      break;
    }
    run_due_tasks(now, &thread);
    const std::int64_t timeout = next_due_ns(now, thread) - clock_->now_ns();
    if (timeout > 0) std::this_thread::sleep_for(std::chrono::nanoseconds(timeout));
  }
}

int NodeRuntime::run_lockstep_master() {
  std::vector<std::string> peers;
  for (const auto& p : options_.run_processes) {
    if (p != options_.process) {
      peers.push_back(p);
    }
  }
  const auto acked = [&](const std::string& p) {
    return !awaits_ack_from(p) || std::find(acked_by_.begin(), acked_by_.end(), p) != acked_by_.end();
  };
  const auto all_acked = [&] { return std::all_of(peers.begin(), peers.end(), acked); };
  const auto missing_acks = [&] {
    std::string list;
    for (const auto& p : peers) {
      if (!acked(p)) {
        list += (list.empty() ? "" : ", ") + p;
      }
    }
    return "tick " + std::to_string(awaited_ack_tick_) + " not acknowledged by " + list;
  };
  // Tick 0 is the start-up handshake: a process acknowledges it once its
  // writers have matched their readers and its readers their writers, so no
  // sample of the run is lost.
  awaited_ack_tick_ = 0;
  tick_.tick(0);
  tick_writer_->publish(tick_);
  std::string unmatched;
  const bool ready =
      wait_until([&] { return all_acked() && endpoints_matched(&unmatched); }, options_.discovery_timeout_s,
                 [&] { return all_acked() ? "own " + unmatched : missing_acks(); }, WakeOn::kAnySample);
  if (!ready) {
    return stop_requested() ? 0 : kExitPeersNeverMatched;
  }
  set_health(msg::HEALTH_OK, "");
  participant_->publications().clear();
  // peer_refs_ keeps the handshake's acks: tick 1's manifest lists them, so
  // a recorder whose reader matched an ack's writer late holds it all the same.
  const std::int64_t step = core::s_to_ns(options_.step_s);
  // After the last working tick comes one closing tick: no work, but its
  // manifest lists what was published during the last working tick, so every
  // process (and the recorder) receives it before exiting.
  std::uint64_t last_working_tick =
      options_.duration_s > 0 ? static_cast<std::uint64_t>(std::llround(options_.duration_s / options_.step_s))
                              : UINT64_MAX - 1;
  std::uint64_t last_tick = last_working_tick + 1;
  std::vector<msg::SampleRef> manifest;
  std::string waiting;
  for (std::uint64_t k = 1; k <= last_tick; ++k) {
    const auto t = static_cast<std::int64_t>(k) * step;
    lockstep_clock_->set_ns(t);
    if (!wait_until([&] { return manifest_satisfied(peer_refs_, &waiting); }, options_.lockstep_timeout_s,
                    [&] { return "tick " + std::to_string(k) + ": waiting for " + waiting; },
                    WakeOn::kAnySampleOrCanFrame)) {
      return stop_requested() ? 0 : kExitLockstepFailed;
    }
    release(peer_refs_);
    if (k <= last_working_tick) {
      run_due_tasks(t);
    }
    manifest.swap(peer_refs_);
    peer_refs_.clear();
    append_own_refs(manifest);
    // Acknowledgements arrive in any order; the watermarks are sorted, which keeps runs bit-identical.
    for (const auto& ref : manifest) core::raise_watermark(watermarks_, ref);
    manifest = watermarks_;
    if ((stop_requested() || finish_requested_) && k < last_working_tick) {
      last_working_tick = k;
      last_tick = k + 1;
    }
    const bool final_tick = k == last_tick;
    tick_.tick(k);
    tick_.sim_time_ns(t);
    tick_.step_ns(step);
    tick_.final_tick(final_tick);
    tick_.manifest().swap(manifest);
    manifest.clear();
    awaited_ack_tick_ = k;
    acked_by_.clear();
    tick_.working().clear();
    for (const auto& p : peers) {
      if (awaits_ack_from(p)) tick_.working().push_back(p);
    }
    tick_writer_->publish(tick_);
    participant_->publications().clear();
    if (!wait_until(all_acked, options_.lockstep_timeout_s, missing_acks, WakeOn::kProtocolSample)) {
      return kExitLockstepFailed;
    }
    ticks_completed_ = k;
    if (final_tick) {
      break;
    }
  }
  spdlog::info("lockstep: {} ticks completed, simulated {:.3f} s", ticks_completed_,
               core::ns_to_s(static_cast<std::int64_t>(std::min(ticks_completed_, last_working_tick)) * step));
  return 0;
}

// Both ways: a writer's first samples reach a reader only once each has
// matched the other, and a sample the reader missed meanwhile is repaired
// only at the writer's next heartbeat, by when a KEEP_LAST history may
// have dropped it (a follower skipping ticks would not notice).
bool NodeRuntime::endpoints_matched(std::string* missing) const {
  return participant_->writers_matched(options_.run_processes, missing) &&
         participant_->readers_matched(options_.run_processes, missing);
}

bool NodeRuntime::awaits_ack_from(const std::string& peer) const {
  if (tick_.final_tick()) return true;
  const auto it = std::find_if(next_tick_of_peer_.begin(), next_tick_of_peer_.end(),
                               [&](const auto& entry) { return entry.first == peer; });
  return it == next_tick_of_peer_.end() || it->second <= awaited_ack_tick_;
}

// A process works on the ticks in which one of its tasks is due; the ticks
// between, it skips: its samples wait in their readers, and the next tick's
// watermarks release them all. A process with a CAN link works on every
// tick, so that its frames are taken in the tick they arrive.
std::uint64_t NodeRuntime::next_work_tick(const msg::ClockTick& tick) const {
  const std::uint64_t next = tick.tick() + 1;
  // Every process works on tick 1, whose manifest lists the handshake's acks.
  if (tick.tick() == 0 || tick.step_ns() <= 0 || !can_channels_.empty() || tasks_.empty()) return next;
  std::int64_t due_ns = tasks_.front().schedule.next_due_ns();
  for (const auto& task : tasks_) due_ns = std::min(due_ns, task.schedule.next_due_ns());
  return std::max(next, core::first_tick_at_or_after(due_ns, tick.step_ns()));
}

int NodeRuntime::run_lockstep_follower() {
  const core::SteadyClock wall;
  std::int64_t last_progress = wall.now_ns();
  std::string waiting;
  while (!stop_requested()) {
    // Between ticks only a tick wakes the wait. While a tick is held for its
    // manifest, any sample does, and CAN frames (not in the DDS wait set)
    // are polled for at 200 us.
    if (!pending_tick_) {
      participant_->wait_for(*protocol_reader_, kWaitSliceNs);
    } else {
      participant_->wait(!can_channels_.empty() ? 200'000 : kWaitSliceNs);
    }
    participant_->drain_readers();
    poll_can();
    const double idle_s = core::ns_to_s(wall.now_ns() - last_progress);
    if (!pending_tick_) {
      if (idle_s > options_.lockstep_timeout_s + options_.discovery_timeout_s) {
        spdlog::error("lockstep: no clock tick from the time master for {:.1f} s", idle_s);
        return kExitLockstepFailed;
      }
      continue;
    }
    const msg::ClockTick& tick = *pending_tick_;
    const bool handshake = tick.tick() == 0;
    if (!handshake && !tick.final_tick() && tick.tick() < next_work_tick_) {
      ticks_completed_ = tick.tick();
      pending_tick_.reset();
      last_progress = wall.now_ns();
      continue;
    }
    const bool ready = handshake ? endpoints_matched(&waiting) : manifest_satisfied(tick.manifest(), &waiting);
    if (!ready) {
      if (idle_s > (handshake ? options_.discovery_timeout_s : options_.lockstep_timeout_s)) {
        spdlog::error("lockstep: tick {}: gave up waiting for {}", tick.tick(), waiting);
        return kExitLockstepFailed;
      }
      continue;
    }
    if (!handshake) {
      lockstep_clock_->set_ns(tick.sim_time_ns());
      release(tick.manifest());
      if (!tick.final_tick()) {
        heartbeat_.state(msg::HEALTH_OK);
        run_due_tasks(tick.sim_time_ns());
      }
    }
    ack_.tick(tick.tick());
    ack_.published().clear();
    append_own_refs(ack_.published());
    next_work_tick_ = next_work_tick(tick);
    ack_.next_tick(next_work_tick_);
    ack_writer_->publish(ack_);
    participant_->publications().clear();
    const bool final_tick = tick.final_tick();
    ticks_completed_ = tick.tick();
    acked_any_ = true;
    pending_tick_.reset();
    last_progress = wall.now_ns();
    if (final_tick) {
      spdlog::info("lockstep: final tick {} acknowledged", ticks_completed_);
      return 0;
    }
  }
  return 0;
}

namespace {
double us(std::int64_t ns) {
  return static_cast<double>(ns) / 1e3;
}
}  // namespace

void NodeRuntime::print_summary() const {
  for (const auto& reader : participant_->readers()) {
    const auto s = reader->latency().summary();
    spdlog::info("topic {:<20} received {:>7}  gaps {:>4}  latency p50 {:.1f} us p99 {:.1f} us max {:.1f} us",
                 reader->spec().name, reader->samples_received(), reader->sequence_gaps(), us(s.p50_ns), us(s.p99_ns),
                 us(s.max_ns));
  }
  for (const auto& task : tasks_) {
    const auto j = task.timing.period_jitter().summary();
    spdlog::info("loop  {:<20} iterations {:>7}  deadline misses {:>4}  period jitter p99 {:.1f} us max {:.1f} us",
                 task.name, task.timing.iterations(), task.timing.deadline_misses(), us(j.p99_ns), us(j.max_ns));
  }
  for (const auto& [name, histogram] : histograms_) {
    const auto s = histogram->summary();
    spdlog::info("chain {:<20} samples {:>7}  p50 {:.1f} us p99 {:.1f} us max {:.1f} us", name, s.count, us(s.p50_ns),
                 us(s.p99_ns), us(s.max_ns));
  }
}

void NodeRuntime::write_metrics() const {
  if (options_.metrics_path.empty()) return;
  std::ofstream out(options_.metrics_path);
  out << "{\"process\":\"" << options_.process << "\",\"mode\":\"" << to_string(options_.mode) << "\",\"transport\":\""
      << options_.transport << "\",\"topics\":[";
  const char* sep = "";
  for (const auto& reader : participant_->readers()) {
    out << sep << "{\"topic\":\"" << reader->spec().name << "\",\"received\":" << reader->samples_received()
        << ",\"own_received\":" << reader->own_samples_received()
        << ",\"before_run\":" << reader->samples_before_measurement() << ",\"gaps\":" << reader->sequence_gaps() << ","
        << dds::latency_json_members(*reader) << "}";
    sep = ",";
  }
  out << "],\"loops\":[";
  sep = "";
  for (const auto& task : tasks_) {
    out << sep << "{\"loop\":\"" << task.name << "\",\"period_ns\":" << task.schedule.period_ns()
        << ",\"iterations\":" << task.timing.iterations() << ",\"deadline_misses\":" << task.timing.deadline_misses()
        << ",\"period_jitter\":" << metrics::to_json(task.timing.period_jitter())
        << ",\"start_lateness\":" << metrics::to_json(task.timing.start_lateness()) << "}";
    sep = ",";
  }
  out << "],\"chains\":[";
  sep = "";
  for (const auto& [name, histogram] : histograms_) {
    out << sep << "{\"chain\":\"" << name << "\",\"latency\":" << metrics::to_json(*histogram) << "}";
    sep = ",";
  }
  out << "],\"counters\":{";
  sep = "";
  for (const auto& [name, value] : counters_) {
    out << sep << "\"" << name << "\":" << *value;
    sep = ",";
  }
  out << "}}\n";
  if (!out) spdlog::error("cannot write the metrics to {}", options_.metrics_path);
}

}  // namespace vil::node
