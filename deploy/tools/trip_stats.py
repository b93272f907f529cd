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


def full_stops(rows):
    """[(t_start, t_end, s_m, lane)] of rows [(t, s, v, lane)]: counted once the speed has stayed below
    STOP_SPEED_MPS for STOP_MIN_S, as `vil experiment` counts them; each lasts until the speed is above again
    (or the rows end)."""
    stops, slow_since, counted = [], None, False
    for t, s, v, lane in rows:
        if v >= STOP_SPEED_MPS:
            if counted:
                stops[-1] = (stops[-1][0], t) + stops[-1][2:]
            slow_since, counted = None, False
            continue
        slow_since = slow_since or (t, s, lane)
        if not counted and t - slow_since[0] >= STOP_MIN_S:
            stops.append((slow_since[0], rows[-1][0], slow_since[1], slow_since[2]))
            counted = True
    return stops


def main():
    rows = []
    for line in sys.stdin:
        d = json.loads(line)["data"]
        rows.append((d["header"]["source_stamp_ns"] * 1e-9, d["s_m"], d["speed_mps"], d.get("lane_index", 0)))
    if not rows:
        sys.exit("trip_stats: no localization samples on stdin")
    print(json.dumps({"distance_m": round(rows[-1][1] - rows[0][1], 1),
                      "travel_time_s": round(rows[-1][0] - rows[0][0], 1), "full_stops": len(full_stops(rows))}))


if __name__ == "__main__":
    main()
