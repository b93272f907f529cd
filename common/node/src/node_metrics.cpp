#include "vil/node/node_metrics.hpp"

#include "vil/log/log.hpp"
#include "vil/node/node_runtime.hpp"

namespace vil::node {

namespace {
double us(std::int64_t ns) {
  return static_cast<double>(ns) / 1e3;
}
}  // namespace

void NodeRuntime::print_summary() const {
  for (const auto& inbound : inbound_) {
    const auto s = inbound->latency().summary();
    spdlog::info("topic {:<20} received {:>7}  gaps {:>4}  latency p50 {:.1f} us p99 {:.1f} us max {:.1f} us",
                 inbound->topic(), inbound->samples_received(), inbound->sequence_gaps(), us(s.p50_ns), us(s.p99_ns),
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

artifacts::TopicMetrics topic_metrics_of(const InboundTopic& reader) {
  return artifacts::TopicMetrics{std::string(reader.topic()),
                                 reader.samples_received(),
                                 reader.own_samples_received(),
                                 reader.samples_before_measurement(),
                                 reader.sequence_gaps(),
                                 artifacts::record_of(reader.latency()),
                                 artifacts::record_of(reader.source_to_reception()),
                                 artifacts::record_of(reader.reception_to_take())};
}

void NodeRuntime::write_metrics() const {
  if (options_.metrics_path.empty()) return;
  artifacts::NodeMetrics m;
  m.process = options_.process;
  m.mode = to_string(options_.mode);
  m.transport = options_.transport;
  for (const auto& inbound : inbound_) m.topics.push_back(topic_metrics_of(*inbound));
  for (const auto& task : tasks_) {
    m.loops.push_back(artifacts::LoopMetrics{
        task.name, task.schedule.period_ns(), task.timing.iterations(), task.timing.deadline_misses(),
        artifacts::record_of(task.timing.period_jitter()), artifacts::record_of(task.timing.start_lateness())});
  }
  for (const auto& [name, histogram] : histograms_) {
    m.chains.push_back(artifacts::ChainMetrics{name, artifacts::record_of(*histogram)});
  }
  for (const auto& [name, value] : counters_) m.counters.emplace_back(name, *value);
  if (auto ok = artifacts::write_node_metrics(options_.metrics_path, m); !ok) {
    spdlog::error("cannot write the metrics: {}", ok.error().message);
  }
}

}  // namespace vil::node
