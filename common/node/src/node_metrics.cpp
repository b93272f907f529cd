#include <fstream>

#include "vil/log/log.hpp"
#include "vil/node/node_runtime.hpp"

namespace vil::node {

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
