#include "vil/metrics/latency_histogram.hpp"

#include <algorithm>

namespace vil::metrics {

std::size_t LatencyHistogram::bucket_index(std::int64_t value_ns) {
  const auto v = static_cast<std::uint64_t>(std::max<std::int64_t>(value_ns, 0));
  if (v < 2 * kSubBuckets) {
    return static_cast<std::size_t>(v);
  }
  const int msb = 63 - __builtin_clzll(v);
  const int shift = msb - kSubBucketBits;
  const std::uint64_t mantissa = v >> shift;  // in [kSubBuckets, 2*kSubBuckets)
  return static_cast<std::size_t>(shift + 1) * kSubBuckets + static_cast<std::size_t>(mantissa - kSubBuckets);
}

std::int64_t LatencyHistogram::bucket_upper_ns(std::size_t index) {
  if (index < 2 * kSubBuckets) {
    return static_cast<std::int64_t>(index);
  }
  const auto shift = static_cast<int>(index / kSubBuckets) - 1;
  const std::uint64_t mantissa = index % kSubBuckets + kSubBuckets;
  return static_cast<std::int64_t>(((mantissa + 1) << shift) - 1);
}

void LatencyHistogram::record(std::int64_t value_ns) {
  if (value_ns < 0) {
    ++negative_;
    value_ns = 0;
  }
  const std::size_t i = std::min(bucket_index(value_ns), kBucketCount - 1);
  ++buckets_[i];
  min_ns_ = count_ == 0 ? value_ns : std::min(min_ns_, value_ns);
  max_ns_ = std::max(max_ns_, value_ns);
  sum_ns_ += static_cast<double>(value_ns);
  ++count_;
}

void LatencyHistogram::reset() {
  *this = LatencyHistogram{};
}

void LatencyHistogram::merge(const LatencyHistogram& other) {
  for (std::size_t i = 0; i < kBucketCount; ++i) {
    buckets_[i] += other.buckets_[i];
  }
  if (other.count_ > 0) {
    min_ns_ = count_ == 0 ? other.min_ns_ : std::min(min_ns_, other.min_ns_);
    max_ns_ = std::max(max_ns_, other.max_ns_);
  }
  count_ += other.count_;
  negative_ += other.negative_;
  sum_ns_ += other.sum_ns_;
}

std::int64_t LatencyHistogram::quantile_ns(double q) const {
  if (count_ == 0) {
    return 0;
  }
  const double clamped = std::clamp(q, 0.0, 1.0);
  auto rank = static_cast<std::uint64_t>(clamped * static_cast<double>(count_) + 0.5);
  rank = std::clamp<std::uint64_t>(rank, 1, count_);
  std::uint64_t seen = 0;
  for (std::size_t i = 0; i < kBucketCount; ++i) {
    seen += buckets_[i];
    if (seen >= rank) {
      return std::min(bucket_upper_ns(i), max_ns_);
    }
  }
  return max_ns_;
}

LatencySummary LatencyHistogram::summary() const {
  LatencySummary s;
  s.count = count_;
  s.min_ns = min_ns_;
  s.p50_ns = quantile_ns(0.50);
  s.p90_ns = quantile_ns(0.90);
  s.p99_ns = quantile_ns(0.99);
  s.p999_ns = quantile_ns(0.999);
  s.max_ns = max_ns_;
  s.mean_ns = count_ == 0 ? 0.0 : sum_ns_ / static_cast<double>(count_);
  s.negative = negative_;
  return s;
}

}  // namespace vil::metrics
