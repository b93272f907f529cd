#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "clock.h"
#include "health.h"
#include "vil/config/config_reader.hpp"
#include "vil/core/clock.hpp"
#include "vil/core/periodic_schedule.hpp"
#include "vil/core/result.hpp"
#include "vil/dds/participant.hpp"
#include "vil/lockstep/follower.hpp"
#include "vil/lockstep/master.hpp"
#include "vil/metrics/loop_timing.hpp"
#include "vil/node/inbound_topic.hpp"
#include "vil/node/lockstep_link.hpp"
#include "vil/node/realtime.hpp"

namespace vil::node {

enum class TimeMode { kRealtime, kLockstep };

// Exit codes of every process: 0 ok, 2 refused to start (bad configuration),
// 3 lockstep protocol gave up (peer late or gone), 4 never matched its peers.
constexpr int kExitRefusedToStart = 2;
constexpr int kExitLockstepFailed = 3;
constexpr int kExitPeersNeverMatched = 4;

std::string join_names(const std::vector<std::string>& names);

std::optional<TimeMode> parse_time_mode(const std::string& text);
const char* to_string(TimeMode mode);

// The stack's heartbeat phase as the shipped YAMLs set it, for a baseline
// that must publish in the same phase (vil-dds-pingpong).
constexpr double kHeartbeatPhaseS = 0.0075;

// Settings every process shares: the `runtime` section of its YAML file plus
// the command line (domain, mode, peers, duration).
struct RuntimeOptions {
  std::string process;
  int domain_id = 0;
  TimeMode mode = TimeMode::kRealtime;
  std::string qos_file;
  // Every process in the run (including this one): who must be matched.
  std::vector<std::string> run_processes;
  double heartbeat_rate_hz = 1.0;
  // Real time: how far into its period the heartbeat is sent. 7.5 ms keeps it
  // off the instants at which the control chain publishes (a period's start,
  // the actuation 3.5 ms into it), where it waited behind vehicle/state
  // (docs/deployment.md, "The control chain's timing").
  double heartbeat_phase_s = kHeartbeatPhaseS;
  // true: the heartbeat reader reads the other processes' heartbeats, not
  // this process's own (dds::Participant::peer_reader); false: every
  // process's, this one's included (the recorder, which records them all).
  bool heartbeats_from_peers_only = true;
  double lockstep_timeout_s = 10.0;
  double discovery_timeout_s = 10.0;
  // Lockstep follower: also receive the ticks it skips (a recorder that
  // records clock/tick); otherwise a content filter keeps them from it.
  bool receive_every_tick = false;
  // Time master only: lockstep step and run length; 0 duration = until stopped.
  bool time_master = false;
  double step_s = 0.01;
  double duration_s = 0.0;
  // Scheduling, affinity and memory locking of the thread that runs the loops.
  RealtimeSettings realtime;
  // Real time: > 0 starts every period on a multiple of this on the steady
  // clock (CLOCK_MONOTONIC), so the processes of one host keep their periods
  // in a known phase to each other; 0: periods count from the process's start.
  double period_grid_s = 0.0;
  // DDS transport: default (built-in SHM + UDPv4), shm or udp (participant profiles in the QoS file).
  std::string transport = "default";
  // Drills only: percentage of this process's outgoing DDS data dropped (see dds::ParticipantOptions).
  int dds_drop_percent = 0;
  // Where to write the run's figures at exit (per-topic latency, loop jitter, the node's own histograms) as JSON.
  std::string metrics_path;
  // DDS Security (dds::ParticipantOptions::security_dir); empty: off.
  std::string security_dir;
  // --check-config: the process validates its configuration and exits
  // before it creates its runtime (check_config_exit).
  bool check_config_only = false;
  // --print-parameters: the process printed its parameter table; it starts nothing.
  bool print_parameters_only = false;
};

// Reads the `runtime` section (heartbeat rate, timeouts, QoS file).
void read_runtime_section(config::ConfigReader& runtime, RuntimeOptions& options);

// Wires one process to DDS and to time. Real-time mode: periodic tasks run on
// the steady clock. Lockstep mode: the time master (vil-twin) publishes
// clock/tick, every other process runs its due tasks for that tick once it
// holds every sample the tick's manifest lists, then acknowledges with what
// it published and the next tick it has a task due in; the master advances
// when every process due in the tick acknowledged.
class NodeRuntime {
 public:
  static core::Result<std::unique_ptr<NodeRuntime>> create(RuntimeOptions options);
  // What create() would refuse before the network (the QoS profiles, the
  // transport's profile, the DDS Security files), without creating anything.
  static core::Status check(const RuntimeOptions& options);
  ~NodeRuntime();

  dds::Participant& participant() { return *participant_; }
  const core::Clock& clock() const { return *clock_; }
  const RuntimeOptions& options() const { return options_; }

  // Registers a periodic task (configure time only; never from inside run()).
  // phase_ns delays its every period against the process's other tasks (a
  // task that consumes in the same period what another one published).
  // In real-time mode, tasks naming the same `thread` run on a thread of
  // their own, so that a slow task of the main thread (a SUMO step) cannot
  // delay them; they must share no unguarded state with the main thread and
  // read no DDS topic (readers are served on the main thread). In lockstep
  // every task runs on the main thread, in registration order.
  void add_periodic(std::string name, double rate_hz, std::function<void(std::int64_t now_ns)> fn,
                    std::int64_t phase_ns = 0, std::string thread = {});
  // Real time, from a task of the main thread: delays every task of that
  // thread by delay_ns from its next period on, keeping their phases to each other.
  void delay_main_thread_tasks(std::int64_t delay_ns);
  // A link besides DDS taking part in lockstep, a CAN bus (configure time only).
  void add_lockstep_link(LockstepLink* link) { links_.push_back(link); }
  // A histogram of the node's own (an end-to-end chain), reported with the others at exit.
  void add_histogram(std::string name, const metrics::LatencyHistogram* histogram) {
    histograms_.emplace_back(std::move(name), histogram);
  }
  // A count the metrics file reports beside the histograms (the actuator unit's fail-safe entries).
  // A count reported in the metrics and in every heartbeat; `value` outlives the runtime's run.
  void add_counter(std::string name, const std::uint64_t* value);
  // Called for every heartbeat received (the actuator unit watches the planner's).
  void on_heartbeat(std::function<void(const msg::Heartbeat&, std::int64_t receive_ns)> fn) {
    heartbeat_callbacks_.push_back(std::move(fn));
  }

  // Reported in the heartbeat; a node sets it from its core's state.
  void set_health(msg::HealthState state, std::string detail);

  // Ends the run early but in order (the time master's run is complete):
  // in lockstep the master sends its closing tick and every peer finishes;
  // in real time it stops like SIGTERM.
  void request_finish();
  // Runs until SIGINT/SIGTERM, the duration, or the final lockstep tick. Returns the exit code.
  int run();

  std::uint64_t ticks_completed() const { return ticks_completed_; }

 private:
  static constexpr std::int64_t kWaitSliceNs = 20'000'000;  // bounds the reaction to a stop request

  explicit NodeRuntime(RuntimeOptions options);
  core::Status wire();
  core::Status wire_lockstep_master();
  core::Status wire_lockstep_follower();
  void publish_heartbeat(std::int64_t now_ns);
  std::vector<std::string> heartbeat_peers() const;
  // thread: only the tasks of that thread ("" the main one); nullptr: all of them.
  void run_due_tasks(std::int64_t now_ns, const std::string* thread = nullptr);
  // The next due time of the tasks of `thread`, at most one wait slice after now.
  std::int64_t next_due_ns(std::int64_t now_ns, const std::string& thread) const;
  void run_task_thread(const std::string& thread, std::int64_t start_ns, std::int64_t duration_ns);
  void release(const lockstep::Manifest& manifest);
  // What this process published since the last call (DDS samples, then the
  // links' running send counts); the publication log starts again.
  lockstep::Manifest take_own_publications();
  lockstep::WorkPlan work_plan() const;
  void poll_links();
  int run_realtime();
  int run_lockstep_master();
  int run_lockstep_follower();
  bool endpoints_matched(std::string* missing) const;
  // What wakes a lockstep wait. A link's frames are not in the DDS wait set:
  // they are polled for every 200 us. A wait for the lockstep protocol's own
  // messages (ticks, acks) leaves the other samples in DDS until it ends:
  // each would wake the process for nothing.
  enum class WakeOn { kAnySample, kAnySampleOrLinkFrame, kProtocolSample };
  bool wait_until(const std::function<bool()>& done, double timeout_s, const std::function<std::string()>& what,
                  WakeOn wake_on);
  void print_summary() const;
  void write_metrics() const;

  struct Task {
    std::string name;
    core::PeriodicSchedule schedule;
    std::int64_t phase_ns;
    std::string thread;
    metrics::LoopTiming timing;
    std::function<void(std::int64_t)> fn;
  };
  class Holdings;

  RuntimeOptions options_;
  std::unique_ptr<core::Clock> clock_;
  core::LockstepClock* lockstep_clock_ = nullptr;
  std::unique_ptr<dds::Participant> participant_;
  std::vector<Task> tasks_;
  std::vector<std::pair<std::string, const metrics::LatencyHistogram*>> histograms_;
  std::vector<std::pair<std::string, const std::uint64_t*>> counters_;
  dds::Writer<msg::Heartbeat>* heartbeat_writer_ = nullptr;
  msg::Heartbeat heartbeat_;
  dds::Writer<msg::ClockTick>* tick_writer_ = nullptr;
  dds::Writer<msg::ClockAck>* ack_writer_ = nullptr;
  // The master's clock/ack reader (never gated), or a follower's clock/tick reader.
  const dds::ReaderBase* protocol_reader_ = nullptr;
  // One per reader of the participant, from run() on.
  std::vector<std::unique_ptr<InboundTopic>> inbound_;
  std::unique_ptr<lockstep::Master> master_;
  std::unique_ptr<lockstep::Follower> follower_;
  std::uint64_t ticks_completed_ = 0;
  bool finish_requested_ = false;
  std::atomic<bool> task_threads_stop_{false};
  bool peers_ever_matched_ = false;
  std::vector<LockstepLink*> links_;
  std::vector<std::function<void(const msg::Heartbeat&, std::int64_t)>> heartbeat_callbacks_;
};

// Installs SIGINT/SIGTERM handlers that ask every run() loop to stop.
void install_stop_signal_handlers();
bool stop_requested();
// Asks every run() loop to stop, as SIGTERM does (a lockstep master still sends its closing tick).
void request_stop();

}  // namespace vil::node
