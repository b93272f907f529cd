#pragma once

#include <cstdint>

#include "vil/metrics/latency_histogram.hpp"

namespace vil::metrics {

// Period jitter and deadline misses of one periodic loop. Fed with the
// scheduled and the actual start time of each iteration; no allocation.
class LoopTiming {
 public:
  explicit LoopTiming(std::int64_t nominal_period_ns) : nominal_period_ns_(nominal_period_ns) {}

  void on_iteration(std::int64_t scheduled_ns, std::int64_t actual_start_ns);

  std::int64_t nominal_period_ns() const { return nominal_period_ns_; }
  // |actual period - nominal period| of consecutive iterations.
  const LatencyHistogram& period_jitter() const { return period_jitter_; }
  // actual start - scheduled start.
  const LatencyHistogram& start_lateness() const { return lateness_; }
  // Iterations that started one whole period or more after they were due.
  std::uint64_t deadline_misses() const { return deadline_misses_; }
  std::uint64_t iterations() const { return iterations_; }

 private:
  std::int64_t nominal_period_ns_;
  std::int64_t last_start_ns_ = 0;
  std::uint64_t iterations_ = 0;
  std::uint64_t deadline_misses_ = 0;
  LatencyHistogram period_jitter_;
  LatencyHistogram lateness_;
};

}  // namespace vil::metrics
