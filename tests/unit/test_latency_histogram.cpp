#include <gtest/gtest.h>

#include <cmath>

#include "vil/metrics/latency_histogram.hpp"

using vil::metrics::LatencyHistogram;

TEST(LatencyHistogram, EmptyHistogramReportsZeros) {
  LatencyHistogram h;
  const auto s = h.summary();
  EXPECT_EQ(s.count, 0u);
  EXPECT_EQ(s.p99_ns, 0);
  EXPECT_EQ(s.max_ns, 0);
}

TEST(LatencyHistogram, SmallValuesAreExact) {
  for (std::int64_t v = 0; v < 64; ++v) {
    EXPECT_EQ(LatencyHistogram::bucket_upper_ns(LatencyHistogram::bucket_index(v)), v);
  }
}

TEST(LatencyHistogram, BucketUpperBoundIsWithinThreePercent) {
  for (std::int64_t v = 64; v < 4'000'000'000LL; v = v * 5 / 4 + 7) {
    const auto upper = LatencyHistogram::bucket_upper_ns(LatencyHistogram::bucket_index(v));
    EXPECT_GE(upper, v);
    EXPECT_LE(static_cast<double>(upper - v), 0.032 * static_cast<double>(v)) << v;
  }
}

TEST(LatencyHistogram, QuantilesOfUniformValuesMatchWithinThreePercent) {
  LatencyHistogram h;
  for (std::int64_t v = 1; v <= 100000; ++v) {
    h.record(v * 1000);  // 1 us .. 100 ms
  }
  const auto s = h.summary();
  EXPECT_EQ(s.count, 100000u);
  EXPECT_NEAR(static_cast<double>(s.p50_ns), 50e6, 0.03 * 50e6);
  EXPECT_NEAR(static_cast<double>(s.p90_ns), 90e6, 0.03 * 90e6);
  EXPECT_NEAR(static_cast<double>(s.p99_ns), 99e6, 0.03 * 99e6);
  EXPECT_NEAR(static_cast<double>(s.p999_ns), 99.9e6, 0.03 * 99.9e6);
  EXPECT_EQ(s.max_ns, 100'000'000);
  EXPECT_EQ(s.min_ns, 1000);
  EXPECT_NEAR(s.mean_ns, 50.0005e6, 1.0);
}

TEST(LatencyHistogram, NegativeSamplesAreCountedAsZero) {
  LatencyHistogram h;
  h.record(-5);
  h.record(10);
  EXPECT_EQ(h.summary().negative, 1u);
  EXPECT_EQ(h.summary().min_ns, 0);
}

TEST(LatencyHistogram, MergeEqualsRecordingEverythingInOne) {
  LatencyHistogram a;
  LatencyHistogram b;
  LatencyHistogram all;
  for (std::int64_t v = 1; v < 5000; ++v) {
    (v % 2 == 0 ? a : b).record(v * 37);
    all.record(v * 37);
  }
  a.merge(b);
  EXPECT_EQ(a.summary().p99_ns, all.summary().p99_ns);
  EXPECT_EQ(a.summary().count, all.summary().count);
  EXPECT_EQ(a.summary().max_ns, all.summary().max_ns);
}
