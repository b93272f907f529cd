#!/usr/bin/python3
"""The report of `vil latency`: reads the metrics the processes and the
baselines wrote into DIR, prints the table, writes JSON and a PNG.

Baselines, measured in the same run on the same machine:
  - DDS: vil-dds-pingpong, one-way latency of vehicle/state (ping -> pong)
    and control/command (pong -> ping), the closed loop's own types, QoS
    profiles and transport, nothing else running; and of health/heartbeat
    (ping -> pong and listener) at the stack's heartbeat rate, the baseline
    of that topic: like each stack process's heartbeat it has two readers in
    two other processes, and its baseline is both readers' samples together.
    Every other topic is set against vehicle/state's.
  - loop jitter: cyclictest at the actuator loop's period and priority.
    Its p99 is a wake-up latency (the actuator loop's start lateness is the
    same measure); its period jitter, the stack's measure, comes from the
    per-cycle latencies it writes with -v.
Goals (issue 8): per-topic p99 <= 1.5 x the DDS baseline's p99; end-to-end
chain p99 < 5 ms; actuator loop period-jitter p99 <= 2 x cyclictest's
period-jitter p99 (the same measure; the ratio to cyclictest's wake-up
latency p99, a measure that counts each late start once, is printed beside).
Each latency is also given in two parts, at Fast DDS's reception stamp (its
receive thread handing the sample to the reader): the transport's part before
it, and the wait for the receiving process's take after it; for the baselines
too. The goals are on the whole latency.
A p99 from fewer than P99_MIN_SAMPLES samples (a 1 Hz heartbeat in a minute),
the topic's or its baseline's, is decided by its few largest samples, so its
ratio is marked as such. Every ratio to a baseline also has a 95 % bootstrap
interval: both histograms resampled, the ratio of the two p99s each time; it
says how far the samples of this run alone leave the ratio open (not how
another run on a noisier or quieter machine would read).
"""
import argparse
import json
import os
import re
import sys

import numpy as np

STACK = ["vil-twin", "vil-planner", "vil-actuator"]
BASELINE_ROLES = ["ping", "pong", "listener"]
TOPIC_GOAL = 1.5
CHAIN_GOAL_US = 5000.0
JITTER_GOAL = 2.0
P99_MIN_SAMPLES = 1000  # ten samples above the p99
BOOTSTRAP_RESAMPLES = 2000
BOOTSTRAP_SEED = 8


def load(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError) as e:
        sys.exit(f"latency report: cannot read {path}: {e}")


def quantile(hist, q):
    """hist: [[upper_us, count], ...] sorted; the upper bound holding quantile q."""
    total = sum(c for _, c in hist)
    seen = 0
    for upper, c in hist:
        seen += c
        if seen >= q * total:
            return upper
    return hist[-1][0] if hist else 0.0


def summary(counts, max_us):
    """counts: {value_us: samples}; the figures of the report, with the sorted histogram."""
    hist = sorted([float(k), v] for k, v in counts.items())
    return {"count": sum(c for _, c in hist), "p50_us": quantile(hist, 0.5), "p90_us": quantile(hist, 0.9),
            "p99_us": quantile(hist, 0.99), "p99_9_us": quantile(hist, 0.999), "max_us": float(max_us),
            "buckets_us": hist}


def cyclictest_summary(path):
    if not os.path.exists(path):
        return None
    thread = load(path)["thread"]["0"]
    return summary(thread["histogram"], thread["max"])


# cyclictest -v: one line per cycle, "thread: cycle: latency_us".
CYCLE_LINE = re.compile(r"^\s*0:\s*(\d+):\s*(\d+)\s*$")


def cyclictest_period_jitter(log_path):
    """|actual period - interval| of consecutive cycles, from the wake-up latencies
    cyclictest -v wrote: its wake-ups are on an absolute grid, so each period is
    the interval plus the change in latency (the stack's loops measure the same)."""
    if not os.path.exists(log_path):
        return None
    last, counts = None, {}
    with open(log_path) as f:
        for line in f:
            m = CYCLE_LINE.match(line)
            if not m:
                continue
            cycle, latency_us = int(m.group(1)), int(m.group(2))
            if last is not None and cycle == last[0] + 1:
                jitter = abs(latency_us - last[1])
                counts[jitter] = counts.get(jitter, 0) + 1
            last = (cycle, latency_us)
    return summary(counts, max(counts)) if counts else None


PARTS = ("source_to_reception", "reception_to_take")


def parts(topic):
    """The p50 and p99 of a metrics file's topic entry's two parts; {} from a file written without them."""
    out = {}
    for part in PARTS:
        s = topic.get(part, {}).get("summary")
        if s and s["count"]:
            out[part] = {"p50_us": s["p50_us"], "p99_us": s["p99_us"]}
    return out


def histogram_quantile_us(buckets, max_us, q):
    """A quantile as the runtime's LatencyHistogram reads it: the upper bound of
    the bucket holding rank round(q n), at most the largest sample."""
    n = sum(c for _, c in buckets)
    if n == 0:
        return 0.0
    rank, seen = min(max(1, int(q * n + 0.5)), n), 0
    for upper, c in buckets:
        seen += c
        if seen >= rank:
            return min(upper, max_us)
    return max_us


def merged_histogram(histograms):
    """Histograms of one topic at several readers ({"summary", "buckets_us"}, the
    runtime's bucket bounds) as one: their samples together."""
    if len(histograms) == 1:
        return histograms[0]
    counts = {}
    for h in histograms:
        for upper, c in h["buckets_us"]:
            counts[upper] = counts.get(upper, 0) + c
    buckets = sorted([u, c] for u, c in counts.items())
    max_us = max(h["summary"]["max_us"] for h in histograms)
    return {"summary": {"count": sum(c for _, c in buckets), "max_us": max_us,
                        **{key: histogram_quantile_us(buckets, max_us, q) for key, q in
                           (("p50_us", 0.5), ("p90_us", 0.9), ("p99_us", 0.99), ("p99_9_us", 0.999))}},
            "buckets_us": buckets}


def baseline_by_topic(baseline_topics):
    """The baseline processes' topic entries, one per topic: a topic read by two
    of them (the heartbeat) with both readers' samples merged, and each reader's
    own p99 kept as "readers"."""
    by_topic = {}
    for t in baseline_topics:
        by_topic.setdefault(t["topic"], []).append(t)
    merged = {}
    for topic, entries in by_topic.items():
        m = {key: merged_histogram([e[key] for e in entries]) for key in ("latency",) + PARTS
             if all(key in e for e in entries)}
        m["topic"] = topic
        m["readers"] = [{"receiver": e.get("receiver"), "count": e["latency"]["summary"]["count"],
                         "p99_us": e["latency"]["summary"]["p99_us"]} for e in entries]
        merged[topic] = m
    return merged


def ratio(value, base):
    return round(value / base, 2) if base else None


def bootstrap_p99_us(buckets, max_us, rng, resamples):
    """The p99 of `resamples` resamples of a histogram ([[upper_us, count], ...]), read as the summary reads it:
    the upper bound of the bucket holding rank round(0.99 n), at most the largest sample."""
    upper = np.minimum(np.array([u for u, _ in buckets], dtype=float), max_us)
    counts = np.array([c for _, c in buckets], dtype=float)
    n = int(counts.sum())
    draws = rng.multinomial(n, counts / n, size=resamples)
    rank = min(max(1, int(0.99 * n + 0.5)), n)
    return upper[(np.cumsum(draws, axis=1) >= rank).argmax(axis=1)]


def p99_ratio_interval(buckets, max_us, base_buckets, base_max_us, resamples=BOOTSTRAP_RESAMPLES):
    """95 % bootstrap interval of p99 / baseline p99; None without samples on either side. Seeded: the same
    files give the same interval."""
    if not buckets or not base_buckets:
        return None
    rng = np.random.default_rng(BOOTSTRAP_SEED)
    ratios = bootstrap_p99_us(buckets, max_us, rng, resamples) / bootstrap_p99_us(base_buckets, base_max_us, rng,
                                                                                    resamples)
    low, high = np.percentile(ratios, [2.5, 97.5])
    return [round(float(low), 2), round(float(high), 2)]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("dir")
    ap.add_argument("--json", required=True)
    ap.add_argument("--png", required=True)
    ap.add_argument("--setup", default="")
    a = ap.parse_args()

    stack = {p: load(os.path.join(a.dir, p + ".json")) for p in STACK}
    # A directory written before the listener existed has the heartbeat at one reader.
    baseline_files = {role: load(os.path.join(a.dir, f"vil-dds-{role}.json")) for role in BASELINE_ROLES
                      if role != "listener" or os.path.exists(os.path.join(a.dir, f"vil-dds-{role}.json"))}
    ping = baseline_files["ping"]
    baselines = baseline_by_topic([{**t, "receiver": f"vil-dds-{role}"} for role, m in baseline_files.items()
                                   for t in m["topics"]])
    base_topic = {topic: t["latency"]["summary"] for topic, t in baselines.items()}
    base_buckets = {topic: t["latency"]["buckets_us"] for topic, t in baselines.items()}
    base_parts = {topic: parts(t) for topic, t in baselines.items()}
    cyclic = cyclictest_summary(os.path.join(a.dir, "cyclictest.json"))
    cyclic_jitter = cyclictest_period_jitter(os.path.join(a.dir, "cyclictest.log"))
    if cyclic_jitter and cyclic:
        cyclic_jitter["ratio_p99_to_its_latency"] = ratio(cyclic_jitter["p99_us"], cyclic["p99_us"])

    topics, loops, chains = [], [], []
    for p, m in stack.items():
        for t in m["topics"]:
            s = t["latency"]["summary"]
            if s["count"] == 0:
                continue
            base_of = t["topic"] if t["topic"] in base_topic else "vehicle/state"
            base = base_topic.get(base_of)
            topics.append({"topic": t["topic"], "receiver": p, **{k: s[k] for k in
                           ("count", "p50_us", "p90_us", "p99_us", "p99_9_us", "max_us")},
                           "baseline_p99_us": base["p99_us"], "baseline_count": base["count"],
                           "ratio_p99": ratio(s["p99_us"], base["p99_us"]),
                           "ratio_p99_interval_95": p99_ratio_interval(
                               t["latency"]["buckets_us"], s["max_us"], base_buckets.get(base_of, []), base["max_us"]),
                           "p99_few_samples": min(s["count"], base["count"]) < P99_MIN_SAMPLES,
                           "parts": parts(t), "baseline_parts": base_parts.get(base_of, {}),
                           "buckets_us": t["latency"]["buckets_us"]})
        for l in m["loops"]:
            s = l["period_jitter"]["summary"]
            entry = {"process": p, "loop": l["loop"], "period_us": l["period_ns"] / 1e3,
                     "iterations": l["iterations"], "deadline_misses": l["deadline_misses"],
                     **{k: s[k] for k in ("p50_us", "p90_us", "p99_us", "p99_9_us", "max_us")},
                     "buckets_us": l["period_jitter"]["buckets_us"]}
            if p == "vil-actuator" and l["loop"] == "actuator" and cyclic:
                # The goal's ratio sets like against like: period jitter against
                # cyclictest's period jitter, start lateness against its wake-up
                # latency. A period jitter counts each late start twice (the
                # period into it and the one out of it), so against a latency
                # it reads high, for cyclictest's own loop too.
                if cyclic_jitter:
                    entry["cyclictest_period_jitter_p99_us"] = cyclic_jitter["p99_us"]
                    entry["ratio_p99"] = ratio(s["p99_us"], cyclic_jitter["p99_us"])
                entry["cyclictest_p99_us"] = cyclic["p99_us"]
                entry["ratio_p99_to_cyclictest_latency"] = ratio(s["p99_us"], cyclic["p99_us"])
                late = l["start_lateness"]["summary"]
                entry["lateness"] = {k: late[k] for k in ("p50_us", "p99_us", "p99_9_us", "max_us")}
                entry["lateness"]["ratio_p99"] = ratio(late["p99_us"], cyclic["p99_us"])
                entry["lateness"]["buckets_us"] = l["start_lateness"]["buckets_us"]
            loops.append(entry)
        for c in m["chains"]:
            s = c["latency"]["summary"]
            chains.append({"chain": c["chain"], "process": p, **{k: s[k] for k in
                           ("count", "p50_us", "p90_us", "p99_us", "p99_9_us", "max_us")},
                           "buckets_us": c["latency"]["buckets_us"]})
            # sensor_to_command is the part of the chain before the actuator unit's actuation task.
            if c["chain"] == "sensor_to_actuation":
                chains[-1]["goal_p99_us"] = CHAIN_GOAL_US

    rt = ping.get("round_trip", {}).get("summary", {})
    # A run in which the actuator unit failed safe measured a vehicle standing
    # still from then on, and its chain holds only the cycles it was ENGAGED.
    failsafe_entries = stack["vil-actuator"].get("counters", {}).get("failsafe_entries", 0)
    report = {"setup": a.setup, "transport": stack["vil-actuator"]["transport"],
              "actuator_failsafe_entries": failsafe_entries,
              "goals": {"topic_p99_ratio": TOPIC_GOAL, "chain_p99_us": CHAIN_GOAL_US, "jitter_p99_ratio": JITTER_GOAL},
              "topics": topics, "chains": chains, "loops": loops,
              "baselines": {"dds_one_way": {k: {**{x: v[x] for x in ("count", "p50_us", "p99_us", "p99_9_us", "max_us")},
                                                "readers": baselines[k]["readers"]}
                                            for k, v in base_topic.items()},
                            "dds_round_trip": {x: rt.get(x) for x in ("count", "p50_us", "p99_us", "max_us")},
                            "cyclictest": {k: v for k, v in (cyclic or {}).items() if k != "buckets_us"},
                            "cyclictest_period_jitter": {k: v for k, v in (cyclic_jitter or {}).items()
                                                         if k != "buckets_us"}}}
    with open(a.json, "w") as f:
        json.dump(report, f, indent=1)
    print_table(report)
    plot(report, base_buckets, cyclic, cyclic_jitter, a.png)
    return 0


def num(v, width):
    """A figure right-aligned in width, or "-" where the run has none (a baseline that failed)."""
    return f"{v:>{width}.0f}" if isinstance(v, (int, float)) else f"{'-':>{width}}"


def print_parts(topics):
    """Where each topic's time went: before Fast DDS's reception, and from it to the take."""
    if not any(t["parts"] for t in topics):
        return
    print(f"\nwhere the time goes: up to Fast DDS's reception, and from it to the receiving process's take (us)")
    print(f"{'':<34} {'to reception':>19} {'reception to take':>19} {'baseline p99':>19}")
    print(f"{'topic':<20} {'receiver':<13} {'p50':>9} {'p99':>9} {'p50':>9} {'p99':>9} {'to rec.':>9} {'to take':>9}")
    for t in sorted(topics, key=lambda t: (t["topic"], t["receiver"])):
        dds, take = t["parts"].get(PARTS[0], {}), t["parts"].get(PARTS[1], {})
        base_dds, base_take = t["baseline_parts"].get(PARTS[0], {}), t["baseline_parts"].get(PARTS[1], {})
        figures = (dds.get("p50_us"), dds.get("p99_us"), take.get("p50_us"), take.get("p99_us"),
                   base_dds.get("p99_us"), base_take.get("p99_us"))
        print(f"{t['topic']:<20} {t['receiver']:<13} " + " ".join(num(v, 9) for v in figures))


def print_table(r):
    print(f"\nvil latency: {r['setup']}")
    print(f"{'topic':<20} {'receiver':<13} {'count':>7} {'p50':>8} {'p90':>8} {'p99':>8} {'p99.9':>8} {'max':>8}"
          f" {'base p99':>9} {'ratio':>6}  {'95 % interval':<13} (us)")
    for t in sorted(r["topics"], key=lambda t: (t["topic"], t["receiver"])):
        interval = t["ratio_p99_interval_95"]
        print(f"{t['topic']:<20} {t['receiver']:<13} {t['count']:>7} {num(t['p50_us'], 8)} {num(t['p90_us'], 8)}"
              f" {num(t['p99_us'], 8)} {num(t['p99_9_us'], 8)} {num(t['max_us'], 8)} {num(t['baseline_p99_us'], 9)}"
              f" {str(t['ratio_p99'] if t['ratio_p99'] is not None else '-'):>6}{'*' if t['p99_few_samples'] else ' '}"
              f" {f'{interval[0]:.2f}-{interval[1]:.2f}' if interval else '-':<13}")
    print(f"95 % interval: of the ratio, from this run's samples alone (both histograms resampled"
          f" {BOOTSTRAP_RESAMPLES} times)")
    print_parts(r["topics"])
    if any(t["p99_few_samples"] for t in r["topics"]):
        print(f"* p99 of fewer than {P99_MIN_SAMPLES} samples, the topic's or its baseline's: its few largest samples"
              " decide it (a longer --duration-s reads it better)")
    for c in r["chains"]:
        print(f"\nend-to-end chain {c['chain']}: {c['count']} cycles, p50 {c['p50_us']:.0f} us, p90 {c['p90_us']:.0f},"
              f" p99 {c['p99_us']:.0f}, p99.9 {c['p99_9_us']:.0f}, max {c['max_us']:.0f}"
              + (f" (goal p99 < {c['goal_p99_us']:.0f})" if "goal_p99_us" in c else ""))
    if r["actuator_failsafe_entries"]:
        print(f"warning: the actuator unit failed safe {r['actuator_failsafe_entries']} time(s) in this run"
              " (vil-actuator.log says why): sensor_to_actuation holds only its ENGAGED cycles, and what follows"
              " a fail-safe stop measures a vehicle standing still")
    rt = r["baselines"]["dds_round_trip"]
    if rt.get("count"):
        print(f"DDS ping-pong round trip: p50 {rt['p50_us']:.0f} us, p99 {rt['p99_us']:.0f} us")
    for topic, b in r["baselines"]["dds_one_way"].items():
        if len(b["readers"]) > 1:
            each = ", ".join(f"{x['p99_us']:.0f} us at {x['receiver']} ({x['count']})" for x in b["readers"])
            print(f"DDS baseline of {topic}: p99 {b['p99_us']:.0f} us over its {len(b['readers'])} readers together;"
                  f" each: {each}")
    print(f"\n{'loop':<28} {'period':>8} {'iter':>7} {'misses':>6} {'p50':>7} {'p99':>7} {'p99.9':>7} {'max':>7}"
          f" {'cyclic p99':>10} {'ratio':>6}   (period jitter; cyclictest's period jitter, us)")
    for l in r["loops"]:
        print(f"{l['process'] + ' ' + l['loop']:<28} {l['period_us']:>8.0f} {l['iterations']:>7} {l['deadline_misses']:>6}"
              f" {l['p50_us']:>7.0f} {l['p99_us']:>7.0f} {l['p99_9_us']:>7.0f} {l['max_us']:>7.0f}"
              f" {num(l.get('cyclictest_period_jitter_p99_us'), 10)} {str(l.get('ratio_p99', '')):>6}")
    cyclic_jitter = r["baselines"]["cyclictest_period_jitter"]
    for l in r["loops"]:
        if "lateness" not in l:
            continue
        late = l["lateness"]
        print(f"{l['process']} {l['loop']} loop start lateness (cyclictest's own measure): p50 {late['p50_us']:.0f} us,"
              f" p99 {late['p99_us']:.0f}, p99.9 {late['p99_9_us']:.0f}, max {late['max_us']:.0f};"
              f" against cyclictest's wake-up latency p99 {l['cyclictest_p99_us']:.0f} us: ratio {late['ratio_p99']}")
        print(f"{l['process']} {l['loop']} loop period jitter p99 against cyclictest's wake-up latency p99 (two"
              f" measures): ratio {l['ratio_p99_to_cyclictest_latency']}"
              + (f"; cyclictest's own: {cyclic_jitter['ratio_p99_to_its_latency']}" if cyclic_jitter else ""))


def plot(r, baseline_buckets, cyclic, cyclic_jitter, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, 3, figsize=(16, 4.8))

    # The share of samples above each value (log scale): the tail a p99 sits
    # in shows, whatever bucket widths the histograms have.
    def step(ax, buckets, label, style="-"):
        if not buckets:
            return
        total = sum(c for _, c in buckets)
        xs, above, seen = [], [], 0
        for upper, c in buckets:
            seen += c
            xs.append(max(upper, 1.0))
            above.append(max((total - seen) / total, 0.5 / total))
        ax.step(xs, above, style, where="post", label=label)

    chain_topics = ("vehicle/state", "control/command", "localization")
    for t in r["topics"]:
        if t["topic"] in chain_topics:
            step(axes[0], t["buckets_us"], f"{t['topic']} -> {t['receiver']}")
    for topic, buckets in baseline_buckets.items():
        step(axes[0], buckets, f"{topic}, DDS ping-pong", "--")
    axes[0].set_title("per-topic latency")
    for c in r["chains"]:
        step(axes[1], c["buckets_us"], c["chain"])
    axes[1].axvline(CHAIN_GOAL_US, color="red", linestyle="--", label="goal p99 5 ms")
    axes[1].set_title("end-to-end chain (CAN in -> CAN out)")
    for l in r["loops"]:
        if l["process"] == "vil-actuator" and l["loop"] == "actuator":
            step(axes[2], l["buckets_us"], "actuator loop period jitter")
            step(axes[2], l["lateness"]["buckets_us"], "actuator loop start lateness")
    if cyclic:
        step(axes[2], cyclic["buckets_us"], "cyclictest wake-up latency (same period)")
    if cyclic_jitter:
        step(axes[2], cyclic_jitter["buckets_us"], "cyclictest period jitter")
    axes[2].set_title("loop jitter")
    for ax in axes:
        ax.set_xscale("log")
        ax.set_xlabel("microseconds")
        ax.set_yscale("log")
        ax.set_ylabel("share of samples above")
        ax.legend(fontsize=7)
    fig.suptitle(f"vil latency: {r['setup']}")
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    print(f"\nwrote {path}")


if __name__ == "__main__":
    sys.exit(main())
