#pragma once

#include <array>
#include <cstdint>
#include <string>

namespace vil::metrics {

struct LatencySummary {
  std::uint64_t count = 0;
  std::int64_t min_ns = 0;
  std::int64_t p50_ns = 0;
  std::int64_t p90_ns = 0;
  std::int64_t p99_ns = 0;
  std::int64_t p999_ns = 0;
  std::int64_t max_ns = 0;
  double mean_ns = 0.0;
  std::uint64_t negative = 0;  // samples below zero (clock skew between hosts), counted as 0
};

// Log-linear histogram of non-negative durations in ns (HdrHistogram-like:
// 32 sub-buckets per power of two, so a reported percentile is within ~3 % of
// the true value). Fixed storage, no allocation: safe in a real-time hot path.
class LatencyHistogram {
 public:
  static constexpr int kSubBucketBits = 5;
  static constexpr int kSubBuckets = 1 << kSubBucketBits;
  static constexpr std::size_t kBucketCount = static_cast<std::size_t>(kSubBuckets) * 2 + 58 * kSubBuckets;

  void record(std::int64_t value_ns);
  void reset();
  void merge(const LatencyHistogram& other);

  std::uint64_t count() const { return count_; }
  // Upper bound of the bucket holding the q-quantile (q in [0,1]), capped at the max seen.
  std::int64_t quantile_ns(double q) const;
  LatencySummary summary() const;

  std::uint64_t bucket_count(std::size_t index) const { return buckets_[index]; }
  static std::size_t bucket_index(std::int64_t value_ns);
  static std::int64_t bucket_upper_ns(std::size_t index);

 private:
  std::array<std::uint64_t, kBucketCount> buckets_{};
  std::uint64_t count_ = 0;
  std::uint64_t negative_ = 0;
  std::int64_t min_ns_ = 0;
  std::int64_t max_ns_ = 0;
  double sum_ns_ = 0.0;
};

}  // namespace vil::metrics
