#include "vil/artifacts/node_metrics.hpp"

#include <nlohmann/json.hpp>

#include "vil/artifacts/json_file.hpp"

namespace vil::artifacts {

NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(LatencySummaryRecord, count, min_us, p50_us, p90_us, p99_us, p99_9_us, max_us,
                                   mean_us, negative)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(HistogramRecord, summary, buckets_us)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(TopicMetrics, topic, received, own_received, before_run, gaps, latency,
                                   source_to_reception, reception_to_take)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(LoopMetrics, loop, period_ns, iterations, deadline_misses, period_jitter,
                                   start_lateness)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(ChainMetrics, chain, latency)

namespace {

double us(std::int64_t ns) {
  return static_cast<double>(ns) / 1e3;
}

}  // namespace

void to_json(nlohmann::json& j, const NodeMetrics& m) {
  auto counters = nlohmann::json::object();
  for (const auto& [name, value] : m.counters) counters[name] = value;
  j = nlohmann::json{{"process", m.process}, {"mode", m.mode},     {"transport", m.transport}, {"topics", m.topics},
                     {"loops", m.loops},     {"chains", m.chains}, {"counters", counters}};
  if (m.round_trip) j["round_trip"] = *m.round_trip;
}

void from_json(const nlohmann::json& j, NodeMetrics& m) {
  j.at("process").get_to(m.process);
  j.at("mode").get_to(m.mode);
  j.at("transport").get_to(m.transport);
  j.at("topics").get_to(m.topics);
  j.at("loops").get_to(m.loops);
  j.at("chains").get_to(m.chains);
  m.counters.clear();
  for (const auto& [name, value] : j.at("counters").items()) m.counters.emplace_back(name, value.get<std::uint64_t>());
  if (j.contains("round_trip")) m.round_trip = j.at("round_trip").get<HistogramRecord>();
}

HistogramRecord record_of(const metrics::LatencyHistogram& histogram) {
  const metrics::LatencySummary s = histogram.summary();
  HistogramRecord r;
  r.summary = LatencySummaryRecord{s.count,       us(s.min_ns), us(s.p50_ns),    us(s.p90_ns), us(s.p99_ns),
                                   us(s.p999_ns), us(s.max_ns), s.mean_ns / 1e3, s.negative};
  for (std::size_t i = 0; i < metrics::LatencyHistogram::kBucketCount; ++i) {
    if (histogram.bucket_count(i) == 0) continue;
    r.buckets_us.emplace_back(us(metrics::LatencyHistogram::bucket_upper_ns(i)), histogram.bucket_count(i));
  }
  return r;
}

const TopicMetrics* NodeMetrics::topic(const std::string& name) const {
  for (const auto& t : topics) {
    if (t.topic == name) return &t;
  }
  return nullptr;
}

std::optional<std::uint64_t> NodeMetrics::counter(const std::string& name) const {
  for (const auto& [n, value] : counters) {
    if (n == name) return value;
  }
  return std::nullopt;
}

core::Status write_node_metrics(const std::string& path, const NodeMetrics& metrics) {
  return write_json_file(path, nlohmann::json(metrics));
}

core::Result<NodeMetrics> read_node_metrics(const std::string& path) {
  return read_json_file<NodeMetrics>(path, "node metrics");
}

}  // namespace vil::artifacts
