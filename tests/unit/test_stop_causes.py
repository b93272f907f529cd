"""Unit tests of deploy/tools/stop_causes.py (issue 7): what stopped the ego, stop by stop."""
import unittest

import stop_causes as sc

LINE_S_M = 300.0
SIGNALS = [{"signal": "I1/1", "stop_line_s_m": LINE_S_M, "phase": "red", "start_s": 0.0, "end_s": 30.0},
           {"signal": "I1/1", "stop_line_s_m": LINE_S_M, "phase": "green", "start_s": 30.0, "end_s": 60.0}]


def standing(t_from, t_to, s_m, lane, dt=0.1):
    return [(round(t_from + k * dt, 2), s_m, 0.0, lane) for k in range(int((t_to - t_from) / dt))]


def moving(t_from, t_to, s_from, speed_mps, lane, dt=0.1):
    return [(round(t_from + k * dt, 2), s_from + speed_mps * k * dt, speed_mps, lane)
            for k in range(int((t_to - t_from) / dt))]


def as_track(rows):
    """A trace's rows (t, s, v, lane) as a world/vehicles track (t, lane, s, v)."""
    return [(t, lane, s, v) for t, s, v, lane in rows]


class FullStops(unittest.TestCase):
    def test_a_stop_is_below_half_a_metre_per_second_for_a_second(self):
        trace = moving(0, 5, 200, 10, 0) + standing(5, 5.9, 250, 0) + moving(5.9, 8, 250, 5, 0) + \
            standing(8, 12, 260, 0) + moving(12, 14, 260, 5, 0)
        self.assertEqual(sc.full_stops(trace), [(8.0, 12.0, 260, 0)])

    def test_a_stop_still_going_when_the_run_ends_counts(self):
        self.assertEqual(len(sc.full_stops(moving(0, 2, 0, 10, 0) + standing(2, 4, 20, 0))), 1)


class Classify(unittest.TestCase):
    def test_first_at_a_red_line(self):
        stop = (10.0, 30.0, 295.0, 0)
        self.assertEqual(sc.classify(stop, SIGNALS, {}, [])["cause"], "red, first at the line")

    def test_in_a_queue_at_red_with_the_other_lane_standing_too(self):
        queue = [("a", 0, 297.0, 0.0), ("b", 0, 290.0, 0.0)]
        other = {"c": as_track(moving(5, 9.9, 270, 5, 1) + standing(9.9, 31, 294.5, 1) + moving(31, 40, 294.5, 5, 1))}
        out = sc.classify((10.0, 32.0, 283.0, 0), SIGNALS, other, queue)
        self.assertEqual((out["cause"], out["own_lane_ahead"], out["other_lane_passed"]), ("red, in a queue", 2, 0))
        self.assertEqual(out["green_in_s"], 20.0)

    def test_the_other_lane_passing_the_place_and_the_light_makes_it_avoidable(self):
        other = {"c": as_track(moving(33, 45, 250, 8, 1))}
        out = sc.classify((34.0, 40.0, 283.0, 0), SIGNALS, other, [("a", 0, 290.0, 0.0)])
        self.assertEqual((out["cause"], out["phase"], out["other_lane_passed"]), ("other lane passed", "green", 1))
        self.assertEqual(out["green_in_s"], 0.0)

    def test_traffic_in_the_own_lane_or_long_before_the_stop_does_not_count(self):
        tracks = {"own": as_track(moving(33, 45, 250, 8, 0)), "early": as_track(moving(0, 12, 250, 8, 1))}
        out = sc.classify((34.0, 40.0, 283.0, 0), SIGNALS, tracks, [("a", 0, 290.0, 0.0)])
        self.assertEqual(out["cause"], "green, in a queue")

    def test_far_from_any_line(self):
        self.assertEqual(sc.classify((10.0, 20.0, 50.0, 0), SIGNALS, {}, [])["cause"], "not at a light")


if __name__ == "__main__":
    unittest.main()
