#!/usr/bin/python3
"""What stopped the ego, stop by stop, in recorded runs of `vil experiment --record DIR`.

For each full stop (below 0.5 m/s for at least 1 s, issue 7's definition) it
finds the next stop line, the signal's phase when the stop began, the vehicles
standing between the ego and the line in its own lane, and whether traffic in
the other lane went past the place where the ego stood, and on through that
light, without a full stop of its own; and how long the red still had to run
(how much later the ego would have had to arrive to pass without stopping).
The other lane passing is the stop a lane choice
could at best have avoided: a vehicle in the other lane made it. It is an upper
bound (the ego would still have had to get into that lane in time, and its
arrival there would have changed the traffic).

    deploy/tools/stop_causes.py DIR [--vil build/bin/vil] [--json FILE]

DIR holds STRATEGY-seedN.trace.csv, .signals.csv and .db, as `vil experiment
--record DIR` writes them; the .db's world/vehicles samples are read with
`vil dump`.
"""
import argparse
import csv
import glob
import itertools
import json
import os
import subprocess
import sys

from trip_stats import STOP_MIN_S, STOP_SPEED_MPS, full_stops  # issue 7's full stop, as vil experiment counts it

LINE_BEHIND_M = 5.0  # a stop this far past a line (the ego's reference point beyond it) is still at it
PASSED_BEYOND_LINE_M = 5.0
CROSSED_BEFORE_S = 2.0  # other-lane traffic that reached the ego's place just before it stopped counts
NOT_AT_A_LIGHT_M = 200.0  # a queue's tail this far back is still at its light; the bus stops are farther
PAST_A_MIDBLOCK_STOP_M = 30.0  # away from a light, the other lane "passed" once this far beyond the ego's place

CAUSES = ["other lane passed", "red, first at the line", "red, in a queue", "green, in a queue", "not at a light"]


def next_light(signals, s_m):
    """(signal, stop_line_s_m) of the first stop line at or ahead of s_m, or None."""
    lines = sorted({(row["stop_line_s_m"], row["signal"]) for row in signals})
    for line_s, name in lines:
        if line_s >= s_m - LINE_BEHIND_M:
            return name, line_s
    return None


def phase_at(signals, name, t):
    for row in signals:
        if row["signal"] == name and row["start_s"] <= t < row["end_s"]:
            return row["phase"]
    return "unknown"


def green_in_s(signals, name, t):
    """Seconds from t to the signal's next green onset (0 in green), or None when the log ends first."""
    if phase_at(signals, name, t) == "green":
        return 0.0
    onsets = [row["start_s"] for row in signals if row["signal"] == name and row["phase"] == "green"
              and row["start_s"] > t]
    return round(min(onsets) - t, 1) if onsets else None


def passed_without_stopping(track, s_from, s_to):
    """Whether a vehicle's track ([(t, lane, s, v)], one lane) goes from s_from past s_to without a full stop."""
    slow_since = None
    for t, _, s, v in track:
        if s < s_from:
            continue
        if s > s_to:
            return True
        if v < STOP_SPEED_MPS:
            slow_since = t if slow_since is None else slow_since
            if t - slow_since >= STOP_MIN_S:
                return False
        else:
            slow_since = None
    return False  # out of view or the run ended before it got there


def other_lane_passed(tracks, lane, t0, t1, s0, line_s):
    """Ids of vehicles outside `lane` that reached s0 in [t0 - CROSSED_BEFORE_S, t1] and went on past the light
    in the lane they reached it in, without a full stop."""
    passed = []
    for vid, track in tracks.items():
        for i in range(1, len(track)):
            (ta, la, sa, _), (tb, lb, sb, _) = track[i - 1], track[i]
            if la != lb or lb == lane or not (sa < s0 <= sb) or not (t0 - CROSSED_BEFORE_S <= tb <= t1):
                continue
            same_lane = list(itertools.takewhile(lambda p: p[1] == lb, track[i - 1:]))
            if passed_without_stopping(same_lane, s0, line_s + PASSED_BEYOND_LINE_M):
                passed.append(vid)
            break
    return passed


def own_lane_ahead(vehicles_at_t0, lane, s0, line_s):
    return sum(1 for _, vl, vs, _ in vehicles_at_t0 if vl == lane and s0 < vs <= line_s + LINE_BEHIND_M)


def classify(stop, signals, tracks, snapshot):
    t0, t1, s0, lane = stop
    light = next_light(signals, s0)
    at_light = light is not None and light[1] - s0 <= NOT_AT_A_LIGHT_M
    name, line_s = light if at_light else ("", s0 + PAST_A_MIDBLOCK_STOP_M)
    out = {"t_s": round(t0, 1), "duration_s": round(t1 - t0, 1), "s_m": round(s0, 1), "lane": lane,
           "signal": name, "to_line_m": round(line_s - s0, 1),
           "phase": phase_at(signals, name, t0) if at_light else "none",
           "own_lane_ahead": own_lane_ahead(snapshot, lane, s0, line_s),
           "green_in_s": green_in_s(signals, name, t0) if at_light else None}
    passed = other_lane_passed(tracks, lane, t0, t1, s0, line_s)
    out["other_lane_passed"] = len(passed)
    if passed:
        out["cause"] = "other lane passed"
    elif not at_light:
        out["cause"] = "not at a light"
    else:
        red = out["phase"] in ("red", "yellow")
        if red and out["own_lane_ahead"] == 0:
            out["cause"] = "red, first at the line"
        else:
            out["cause"] = ("red" if red else "green") + ", in a queue"
    return out


def read_trace(path):
    with open(path) as f:
        return [(float(r["t_s"]), float(r["s_m"]), float(r["speed_mps"]), int(r["lane_index"]))
                for r in csv.DictReader(f)]


def read_signals(path):
    with open(path) as f:
        return [{"signal": r["signal"], "stop_line_s_m": float(r["stop_line_s_m"]), "phase": r["phase"],
                 "start_s": float(r["start_s"]), "end_s": float(r["end_s"])} for r in csv.DictReader(f)]


def read_vehicles(vil, db):
    """({id: [(t, lane, s, v)]}, {t: [(id, lane, s, v)]}) from the recording's world/vehicles."""
    dump = subprocess.run([vil, "dump", db, "--topic", "world/vehicles"], capture_output=True, text=True)
    if dump.returncode != 0:
        sys.exit(f"stop causes: vil dump {db} failed: {dump.stderr.strip()}")
    tracks, by_time = {}, {}
    for line in dump.stdout.splitlines():
        d = json.loads(line)["data"]
        t = round(d["header"]["source_stamp_ns"] * 1e-9, 2)
        here = [(v["id"], v["lane_index"], v["s_m"], v["speed_mps"]) for v in d["vehicles"]]
        by_time[t] = here
        for vid, lane, s, v in here:
            tracks.setdefault(vid, []).append((t, lane, s, v))
    return tracks, by_time


def snapshot_at(by_time, t):
    times = sorted(by_time)
    best = min(times, key=lambda x: abs(x - t)) if times else None
    return by_time.get(best, [])


def analyse_run(prefix, vil):
    trace, signals = read_trace(prefix + ".trace.csv"), read_signals(prefix + ".signals.csv")
    tracks, by_time = read_vehicles(vil, prefix + ".db")
    stops = [classify(s, signals, tracks, snapshot_at(by_time, s[0])) for s in full_stops(trace)]
    return {"run": os.path.basename(prefix), "stops": stops,
            "by_cause": {c: sum(1 for s in stops if s["cause"] == c) for c in CAUSES}}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("dir")
    ap.add_argument("--vil", default=os.path.join(os.path.dirname(__file__), "../../build/bin/vil"))
    ap.add_argument("--json")
    a = ap.parse_args()
    prefixes = sorted(p[:-len(".trace.csv")] for p in glob.glob(os.path.join(a.dir, "*-seed*.trace.csv")))
    if not prefixes:
        sys.exit(f"stop causes: no STRATEGY-seedN.trace.csv in {a.dir}")
    runs = [analyse_run(p, a.vil) for p in prefixes]
    print(f"{'run':<22} {'stops':>5} " + " ".join(f"{c:>22}" for c in CAUSES))
    for r in runs:
        print(f"{r['run']:<22} {len(r['stops']):>5} " + " ".join(f"{r['by_cause'][c]:>22}" for c in CAUSES))
    if a.json:
        with open(a.json, "w") as f:
            json.dump(runs, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
