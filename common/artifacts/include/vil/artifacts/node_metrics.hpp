#pragma once

// A process's figures of one run (`--metrics FILE`): per topic its samples
// and latency, per loop its jitter, its own chains and counters. Written at
// exit by every node (NodeRuntime) and by vil-dds-pingpong; read by
// `vil latency`'s report (deploy/tools/latency_report.py) and the tests.

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "vil/core/result.hpp"
#include "vil/metrics/latency_histogram.hpp"

namespace vil::artifacts {

struct LatencySummaryRecord {
  std::uint64_t count = 0;
  double min_us = 0.0;
  double p50_us = 0.0;
  double p90_us = 0.0;
  double p99_us = 0.0;
  double p99_9_us = 0.0;
  double max_us = 0.0;
  double mean_us = 0.0;
  std::uint64_t negative = 0;
};

// The summary and the non-empty buckets as (upper bound in us, count).
struct HistogramRecord {
  LatencySummaryRecord summary;
  std::vector<std::pair<double, std::uint64_t>> buckets_us;
};
HistogramRecord record_of(const metrics::LatencyHistogram& histogram);

struct TopicMetrics {
  std::string topic;
  std::uint64_t received = 0;
  std::uint64_t own_received = 0;
  std::uint64_t before_run = 0;
  std::uint64_t gaps = 0;
  HistogramRecord latency;
  HistogramRecord source_to_reception;
  HistogramRecord reception_to_take;
};

struct LoopMetrics {
  std::string loop;
  std::int64_t period_ns = 0;
  std::uint64_t iterations = 0;
  std::uint64_t deadline_misses = 0;
  HistogramRecord period_jitter;
  HistogramRecord start_lateness;
};

struct ChainMetrics {
  std::string chain;
  HistogramRecord latency;
};

struct NodeMetrics {
  std::string process;
  std::string mode;
  std::string transport;
  std::vector<TopicMetrics> topics;
  std::vector<LoopMetrics> loops;
  std::vector<ChainMetrics> chains;
  std::vector<std::pair<std::string, std::uint64_t>> counters;
  // vil-dds-pingpong's ping only.
  std::optional<HistogramRecord> round_trip;

  const TopicMetrics* topic(const std::string& name) const;
  std::optional<std::uint64_t> counter(const std::string& name) const;
};

core::Status write_node_metrics(const std::string& path, const NodeMetrics& metrics);
core::Result<NodeMetrics> read_node_metrics(const std::string& path);

}  // namespace vil::artifacts
