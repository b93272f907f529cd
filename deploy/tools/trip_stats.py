#!/usr/bin/env python3
"""Trip figures of a recorded run: distance, travel time and full stops.

Reads `vil dump RECORDING --topic localization` (JSON lines) on stdin:
    build/bin/vil dump run.db --topic localization | deploy/tools/trip_stats.py
A full stop is the speed below 0.5 m/s for at least 1 s (issue 7's definition).
"""
import json
import sys

STOP_SPEED_MPS = 0.5
STOP_MIN_S = 1.0


def main():
    first = last = None
    stops = 0
    slow_since = None
    counted = False
    for line in sys.stdin:
        d = json.loads(line)["data"]
        t = d["header"]["source_stamp_ns"] * 1e-9
        s, v = d["s_m"], d["speed_mps"]
        first = first or (t, s)
        last = (t, s)
        if v < STOP_SPEED_MPS:
            slow_since = t if slow_since is None else slow_since
            if not counted and t - slow_since >= STOP_MIN_S:
                stops += 1
                counted = True
        else:
            slow_since, counted = None, False
    if first is None:
        sys.exit("trip_stats: no localization samples on stdin")
    print(json.dumps({"distance_m": round(last[1] - first[1], 1), "travel_time_s": round(last[0] - first[0], 1),
                      "full_stops": stops}))


if __name__ == "__main__":
    main()
