"""Unit tests of deploy/tools/latency_report.py (issue 8): the bootstrap interval of a p99 ratio, and a
baseline topic read by two readers."""
import unittest

import latency_report as lr


def histogram(samples_per_bucket, uppers_us):
    return [[u, c] for u, c in zip(uppers_us, samples_per_bucket) if c]


UPPERS_US = [100.0, 120.0, 150.0, 200.0, 300.0, 500.0, 800.0]


class P99RatioInterval(unittest.TestCase):
    def test_a_histogram_against_itself_brackets_one(self):
        h = histogram([4000, 3000, 2000, 700, 200, 80, 20], UPPERS_US)
        low, high = lr.p99_ratio_interval(h, 800.0, h, 800.0)
        self.assertLessEqual(low, 1.0)
        self.assertGreaterEqual(high, 1.0)

    def test_fewer_samples_leave_the_ratio_more_open(self):
        many = histogram([4000, 3000, 2000, 700, 200, 80, 20], UPPERS_US)
        few = histogram([40, 30, 20, 7, 2, 1, 0], UPPERS_US)
        low_many, high_many = lr.p99_ratio_interval(many, 800.0, many, 800.0)
        low_few, high_few = lr.p99_ratio_interval(few, 500.0, many, 800.0)
        self.assertGreater(high_few - low_few, high_many - low_many)

    def test_a_slower_topic_reads_above_its_baseline(self):
        base = histogram([4000, 3000, 2000, 900, 100, 0, 0], UPPERS_US)
        slow = histogram([0, 0, 1000, 3000, 4000, 1500, 500], UPPERS_US)
        low, high = lr.p99_ratio_interval(slow, 800.0, base, 300.0)
        self.assertGreater(low, 1.0)
        self.assertLessEqual(high, 800.0 / 200.0)

    def test_the_resampled_p99_is_read_as_the_summary_reads_it(self):
        # All samples in one bucket whose bound is beyond the largest sample: every p99 is that sample.
        one = [[1000.0, 500]]
        self.assertEqual(lr.p99_ratio_interval(one, 640.0, [[320.0, 500]], 320.0), [2.0, 2.0])

    def test_the_same_files_give_the_same_interval_and_none_without_samples(self):
        h = histogram([40, 30, 20, 7, 2, 1, 0], UPPERS_US)
        self.assertEqual(lr.p99_ratio_interval(h, 500.0, h, 500.0), lr.p99_ratio_interval(h, 500.0, h, 500.0))
        self.assertIsNone(lr.p99_ratio_interval([], 0.0, h, 500.0))


def entry(receiver, buckets, max_us):
    h = {"summary": {"count": sum(c for _, c in buckets), "max_us": max_us,
                     "p99_us": lr.histogram_quantile_us(buckets, max_us, 0.99)}, "buckets_us": buckets}
    return {"topic": "health/heartbeat", "receiver": receiver, "latency": h}


class BaselineOfTwoReaders(unittest.TestCase):
    def test_the_quantile_is_read_as_the_runtime_reads_it(self):
        h = histogram([50, 30, 20], UPPERS_US)
        self.assertEqual(lr.histogram_quantile_us(h, 150.0, 0.5), 100.0)
        self.assertEqual(lr.histogram_quantile_us(h, 140.0, 0.99), 140.0)  # at most the largest sample
        self.assertEqual(lr.histogram_quantile_us([], 0.0, 0.99), 0.0)

    def test_a_topic_at_two_readers_is_both_readers_samples_together(self):
        first = entry("vil-dds-pong", histogram([90, 10, 0, 0, 0], UPPERS_US), 120.0)
        second = entry("vil-dds-listener", histogram([0, 0, 50, 45, 5], UPPERS_US), 300.0)
        merged = lr.baseline_by_topic([first, second])["health/heartbeat"]
        s = merged["latency"]["summary"]
        self.assertEqual(s["count"], 200)
        self.assertEqual(s["max_us"], 300.0)
        self.assertEqual(s["p50_us"], 120.0)  # rank 100: the last of the first reader's samples
        self.assertEqual(s["p99_us"], 300.0)  # rank 198: in the second reader's slowest bucket
        self.assertEqual([r["receiver"] for r in merged["readers"]], ["vil-dds-pong", "vil-dds-listener"])
        self.assertEqual([r["p99_us"] for r in merged["readers"]], [120.0, 300.0])

    def test_a_topic_at_one_reader_is_its_own(self):
        only = entry("vil-dds-pong", histogram([90, 10], UPPERS_US), 120.0)
        merged = lr.baseline_by_topic([only])["health/heartbeat"]
        self.assertEqual(merged["latency"], only["latency"])
        self.assertEqual(len(merged["readers"]), 1)


if __name__ == "__main__":
    unittest.main()
