// vil-dds-pingpong: the DDS baseline of `vil latency`. Two processes and
// nothing of the stack between them: "ping" publishes vehicle/state at the
// actuator unit's rate, "pong" answers each sample at once with a
// control/command; "ping" also publishes health/heartbeat at the stack's
// heartbeat rate and phase, which "pong" and "listener" only read: the stack's
// heartbeat goes from each process to its two peers, so the baseline's goes
// to two readers in two processes as well. Same message types, sizes, rates,
// QoS profiles and transport as the stack, so its per-topic latency can be
// read as a ratio to what Fast DDS alone gives on this machine.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <thread>

#include "control.h"
#include "health.h"
#include "vehicle.h"
#include "vil/core/periodic_schedule.hpp"
#include "vil/dds/participant.hpp"
#include "vil/log/log.hpp"
#include "vil/metrics/latency_histogram.hpp"
#include "vil/node/node_cli.hpp"
#include "vil/node/node_metrics.hpp"
#include "vil/node/node_runtime.hpp"

namespace {

constexpr std::int64_t kPongWaitSliceNs = 100'000'000;

struct Args {
  std::string role;
  int domain = 0;
  std::string transport = "default";
  double duration_s = 10.0;
  double rate_hz = 100.0;
  double heartbeat_rate_hz = 1.0;
  double heartbeat_phase_s = vil::node::kHeartbeatPhaseS;
  int heartbeat_readers = 1;
  std::string metrics;
  int sched_fifo_priority = 0;
  std::string qos = std::string(VIL_DEPLOY_DIR) + "/qos/vil_qos.xml";
};

using InboundTopics = std::vector<std::unique_ptr<vil::node::InboundTopic>>;

void write_metrics(const Args& a, const InboundTopics& inbound, const vil::metrics::LatencyHistogram* rtt) {
  if (a.metrics.empty()) return;
  vil::artifacts::NodeMetrics m;
  m.process = "vil-dds-" + a.role;
  m.mode = "realtime";
  m.transport = a.transport;
  for (const auto& r : inbound) m.topics.push_back(vil::node::topic_metrics_of(*r));
  if (rtt != nullptr) m.round_trip = vil::artifacts::record_of(*rtt);
  if (auto ok = vil::artifacts::write_node_metrics(a.metrics, m); !ok) {
    std::fprintf(stderr, "vil-dds-pingpong: %s\n", ok.error().message.c_str());
  }
}

int run(const Args& a) {
  const vil::core::SteadyClock clock;
  vil::node::RealtimeSettings realtime;
  if (a.sched_fifo_priority > 0) realtime.set_fifo(a.sched_fifo_priority);
  for (const auto& warning : vil::node::apply_realtime_settings(realtime)) spdlog::warn("{}", warning);
  vil::dds::ParticipantOptions options{"vil-dds-" + a.role, a.domain, a.qos};
  if (a.transport != "default") options.participant_profile = "participant/" + a.transport;
  auto created = vil::dds::Participant::create(options, clock);
  if (!created) {
    spdlog::error("{}", created.error().message);
    return 2;
  }
  auto& p = *created.value();
  const bool ping = a.role == "ping";
  const bool listener = a.role == "listener";
  auto state_w = ping ? p.writer<vil::msg::VehicleState>(vil::dds::topic::kVehicleState) : nullptr;
  auto command_w = ping || listener ? nullptr : p.writer<vil::msg::ControlCommand>(vil::dds::topic::kControlCommand);
  auto heartbeat_w = ping ? p.writer<vil::msg::Heartbeat>(vil::dds::topic::kHeartbeat) : nullptr;
  vil::metrics::LatencyHistogram rtt;
  vil::msg::ControlCommand answer;
  if (ping) {
    auto r = p.reader<vil::msg::ControlCommand>(vil::dds::topic::kControlCommand);
    if (!r || !state_w || !heartbeat_w) return 2;
    r.value().on_message([&](const vil::msg::ControlCommand& c, const vil::dds::SampleMeta& m) {
      if (c.vehicle_sensor_ns() > 0) rtt.record(m.receive_ns - c.vehicle_sensor_ns());
    });
  } else if (listener) {
    auto heartbeats = p.reader<vil::msg::Heartbeat>(vil::dds::topic::kHeartbeat);
    if (!heartbeats) return 2;
  } else {
    auto r = p.reader<vil::msg::VehicleState>(vil::dds::topic::kVehicleState);
    auto heartbeats = p.reader<vil::msg::Heartbeat>(vil::dds::topic::kHeartbeat);
    if (!r || !command_w || !heartbeats) return 2;
    r.value().on_message([&](const vil::msg::VehicleState& s, const vil::dds::SampleMeta&) {
      answer.vehicle_sensor_ns(s.sensor_receive_ns());
      command_w.value()->publish(answer);
    });
  }
  InboundTopics inbound;
  for (const auto& r : p.readers()) inbound.push_back(std::make_unique<vil::node::InboundTopic>(*r));
  const auto start_ns = clock.now_ns();
  const auto end_ns = start_ns + vil::core::s_to_ns(a.duration_s);
  // The stack's schedules: a period missed in a stall is skipped, not caught
  // up in a burst; the heartbeat off vehicle/state's instants, as the stack's.
  vil::core::PeriodicSchedule state_due(static_cast<std::int64_t>(1e9 / a.rate_hz), start_ns);
  vil::core::PeriodicSchedule heartbeat_due(static_cast<std::int64_t>(1e9 / a.heartbeat_rate_hz),
                                            start_ns + vil::core::s_to_ns(a.heartbeat_phase_s));
  vil::msg::VehicleState state;
  vil::msg::Heartbeat heartbeat;
  heartbeat.process("vil-dds-ping");
  heartbeat.state(vil::msg::HEALTH_OK);
  // All sleep in the wait set between samples: the readers until a sample (at
  // most 100 ms, to see a stop request), the ping until its next period,
  // also before the pong matched.
  while (clock.now_ns() < end_ns && !vil::node::stop_requested()) {
    const auto now = clock.now_ns();
    if (ping && state_due.is_due(now)) {
      if (state_w.value()->matched_readers() > 0) {
        state.sensor_receive_ns(now);
        state_w.value()->publish(state);
      }
      state_due.mark_run(now);
    }
    if (ping && heartbeat_due.is_due(now)) {
      // Not before every reader matched: a late reader would get the last one as history, late.
      if (heartbeat_w.value()->matched_readers() >= a.heartbeat_readers) {
        heartbeat_w.value()->publish(heartbeat);
      }
      heartbeat_due.mark_run(now);
    }
    const auto next_due_ns = std::min(state_due.next_due_ns(), heartbeat_due.next_due_ns());
    const auto wake_ns = std::min(ping ? next_due_ns : now + kPongWaitSliceNs, end_ns);
    p.wait(std::max<std::int64_t>(0, wake_ns - clock.now_ns()));
    p.drain_readers();
  }
  write_metrics(a, inbound, ping ? &rtt : nullptr);
  const auto s = rtt.summary();
  if (ping)
    spdlog::info("round trip: {} samples, p50 {:.1f} us, p99 {:.1f} us", s.count, static_cast<double>(s.p50_ns) / 1e3,
                 static_cast<double>(s.p99_ns) / 1e3);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"vil-dds-pingpong: the raw Fast DDS baseline of vil latency (vehicle/state out, control/command back)"};
  Args a;
  app.add_option("role", a.role, "ping | pong | listener (reads ping's heartbeat only)")
      ->required()
      ->check(CLI::IsMember({"ping", "pong", "listener"}));
  app.add_option("--domain", a.domain, "DDS domain")->check(CLI::Range(0, 232))->required();
  app.add_option("--transport", a.transport, "default|shm|udp")->check(CLI::IsMember({"default", "shm", "udp"}));
  app.add_option("--duration-s", a.duration_s, "how long")->check(vil::node::positive_number());
  app.add_option("--rate-hz", a.rate_hz, "ping's publication rate")->check(CLI::Range(1.0, 10000.0));
  app.add_option("--heartbeat-rate-hz", a.heartbeat_rate_hz, "ping's heartbeat rate (the stack's: 1 Hz)")
      ->check(CLI::Range(0.1, 100.0));
  app.add_option("--heartbeat-phase-s", a.heartbeat_phase_s,
                 "how far into vehicle/state's period the heartbeat goes out (the stack's runtime.heartbeat_phase_s)")
      ->check(CLI::Range(0.0, 10.0));
  app.add_option("--heartbeat-readers", a.heartbeat_readers, "ping's heartbeat waits for this many readers")
      ->check(CLI::Range(1, 8));
  app.add_option("--metrics", a.metrics, "write the latency figures as JSON here");
  app.add_option("--sched-fifo", a.sched_fifo_priority, "every thread SCHED_FIFO at this priority, as the stack's")
      ->check(CLI::Range(1, 99));
  CLI11_PARSE(app, argc, argv);
  vil::log::init("vil-dds-" + a.role, "info");
  vil::node::install_stop_signal_handlers();
  return run(a);
}
