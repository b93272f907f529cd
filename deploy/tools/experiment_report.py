#!/usr/bin/python3
"""The report of `vil experiment` (`vil report DIR`): an HTML page with PNG
figures, from what the experiment wrote into DIR: experiment.json (the
figures of every run, its full stops and lane changes) and, per run,
STEM.trace.csv (the ego at 10 Hz with the energy measured so far) and
STEM.signals.csv (every signal's phase intervals, from the recorded SPaT).

Figures: (a) MPGe per run and strategy, as the paper's Fig. 7; (b) for the
median run of each strategy, a time-space diagram with each stop line's red
intervals and the full stops, and the speed over distance, as Fig. 8;
(c) cumulative energy over distance; (d) the lane over distance with the
lane-change points; (e) with more than one demand scale, the change
against the first strategy seed by seed (MPGe, full stops, travel time)
against the demand, with the 95 % bootstrap intervals. The tables are per
demand scale, with what the full stops stopped for; figures (a) to (d) show
the runs at the scenario's own demand (scale 1) where there are any, else
at the first scale. The page opens from disk; a short script on it says
which figure, if any, did not load.
"""
import argparse
import csv
import html
import json
import os
import statistics
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

COLOURS = {"baseline": "#7f7f7f", "proposed": "#1f77b4", "selector_only": "#ff7f0e", "energy_only": "#2ca02c"}
PHASE_COLOURS = {"red": "#d62728", "yellow": "#f2c200"}
METRICS = [  # key, heading, digits
    ("mpge", "MPGe", 1),
    ("energy_kwh", "kWh (CAN)", 3),
    ("model_energy_kwh", "kWh (model)", 3),
    ("full_stops", "full stops", 1),
    ("travel_time_s", "travel time [s]", 0),
    ("lane_changes", "lane changes", 1),
    ("lane_change_failures", "LC failures", 1),
    ("min_gap_m", "min gap [m]", 1),
    ("ego_collisions", "collisions", 0),
    ("failsafe_activations", "fail-safe", 0),
]


def fail(message):
    sys.exit(f"vil report: {message}")


STOP_CAUSES = [  # key in stops_by_cause, heading
    ("other_lane_passed", "other lane passed"),
    ("red_first_at_line", "red, first at the line"),
    ("red_in_queue", "red, in a queue"),
    ("green_in_queue", "green, in a queue"),
    ("not_at_a_light", "not at a light"),
]


def load_experiment(directory):
    """experiment.json as vil experiment writes it (ExperimentTable): the
    strategies, the demand scales, the runs (each with its trace and signal
    intervals read from STEM.trace.csv and STEM.signals.csv) and each
    strategy against the first seed by seed ("paired")."""
    path = os.path.join(directory, "experiment.json")
    try:
        with open(path) as f:
            experiment = json.load(f)
        runs = experiment["runs"]
        missing = [k for k in ("strategies", "demand_scales", "paired") if k not in experiment]
        missing += [f"runs[{i}].stem" for i, r in enumerate(runs) if "stem" not in r]
        if missing:
            raise KeyError(", ".join(missing))
    except (OSError, ValueError, KeyError) as e:
        fail(f"cannot read {path}: {e} (written by an older vil experiment? re-measure with --measure-only)")
    if not runs:
        fail(f"{path} holds no run")
    for r in runs:
        stem = os.path.join(directory, r["stem"])
        r["trace"] = read_csv(stem + ".trace.csv", float)
        r["signals"] = read_csv(stem + ".signals.csv", None)
    return experiment


def read_csv(path, convert):
    try:
        with open(path) as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        fail(f"cannot read {path}: {e} (made by vil experiment since the report exists; re-measure with --measure-only)")
    if convert is None:
        return rows
    return {key: [convert(row[key]) for row in rows] for key in (rows[0].keys() if rows else [])}


def figure_demand(experiment, out):
    """The change of each strategy against the first against the demand scale, seed by seed, with its interval."""
    reference = experiment["strategies"][0]
    scales = experiment["demand_scales"]
    panels = [("mpge", "MPGe against " + reference + " [%]", True), ("full_stops", "full stops against " + reference, False),
              ("travel_time_s", "travel time against " + reference + " [%]", True)]
    fig, axes = plt.subplots(1, 3, figsize=(15, 4))
    for ax, (figure, ylabel, percent) in zip(axes, panels):
        for strategy in experiment["strategies"][1:]:
            xs, ys, lows, highs = [], [], [], []
            for scale in scales:
                p = next((p for p in experiment["paired"] if p["strategy"] == strategy and p["figure"] == figure
                          and p["demand_scale"] == scale and p["seeds"] > 0), None)
                ref = [r[figure] for r in experiment["runs"] if r["strategy"] == reference
                       and r["demand_scale"] == scale and not r["error"]]
                if p is None or not ref:
                    continue
                unit = 100.0 / statistics.mean(ref) if percent and statistics.mean(ref) else 1.0
                xs.append(scale)
                ys.append(p["mean"] * unit)
                lows.append((p["mean"] - p["interval_95_low"]) * unit)
                highs.append((p["interval_95_high"] - p["mean"]) * unit)
            ax.errorbar(xs, ys, yerr=[lows, highs], marker="o", capsize=4, color=colour(strategy), label=strategy)
        ax.axhline(0.0, color=colour(reference), linewidth=1)
        ax.set_xlabel("demand scale (1: the scenario's demand)")
        ax.set_ylabel(ylabel)
        ax.legend()
    fig.suptitle("seed by seed against " + reference + ": mean difference, bars: 95 % bootstrap interval")
    save(fig, out)


def median_run(runs, strategy):
    mine = sorted((r for r in runs if r["strategy"] == strategy and r["trace"].get("t_s")), key=lambda r: r["mpge"])
    return mine[(len(mine) - 1) // 2] if mine else None


def colour(strategy):
    return COLOURS.get(strategy, "#9467bd")


def figure_mpge(runs, strategies, out):
    seeds = sorted({r["seed"] for r in runs})
    width = 0.8 / len(strategies)
    fig, ax = plt.subplots(figsize=(8, 4))
    for k, s in enumerate(strategies):
        by_seed = {r["seed"]: r["mpge"] for r in runs if r["strategy"] == s}
        xs = [i + (k - (len(strategies) - 1) / 2) * width for i in range(len(seeds))]
        ax.bar(xs, [by_seed.get(seed, 0.0) for seed in seeds], width, label=s, color=colour(s))
        ax.axhline(statistics.mean(by_seed.values()), color=colour(s), linestyle="--", linewidth=1)
    ax.set_xticks(range(len(seeds)), [f"seed {s}" for s in seeds])
    ax.set_ylabel("MPGe")
    ax.set_title("MPGe per run (dashed: mean)")
    ax.legend()
    save(fig, out)


def stop_lines(run):
    lines = {}
    for row in run["signals"]:
        lines.setdefault(row["signal"], float(row["stop_line_s_m"]))
    return lines


def figure_time_space(medians, out):
    fig, axes = plt.subplots(1, len(medians), figsize=(6 * len(medians), 5), squeeze=False, sharey=True)
    for ax, (strategy, run) in zip(axes[0], medians):
        t0 = run["trace"]["t_s"][0]
        for row in run["signals"]:
            if row["phase"] in PHASE_COLOURS:
                s = float(row["stop_line_s_m"])
                ax.plot([float(row["start_s"]) - t0, float(row["end_s"]) - t0], [s, s],
                        color=PHASE_COLOURS[row["phase"]], linewidth=3, solid_capstyle="butt")
        ax.plot([t - t0 for t in run["trace"]["t_s"]], run["trace"]["s_m"], color=colour(strategy), linewidth=1.5)
        stops = run.get("stops", [])
        ax.plot([e["t_s"] - t0 for e in stops], [e["s_m"] for e in stops], "kx", label=f"full stops ({len(stops)})")
        ax.set_title(f"{strategy}, seed {run['seed']} (median MPGe {run['mpge']:.1f})")
        ax.set_xlabel("time [s]")
        ax.legend(loc="lower right")
        ax.set_xlim(left=0)
    axes[0][0].set_ylabel("distance along the route [m]; bars: red and yellow at each stop line")
    save(fig, out)


def figure_over_distance(medians, runs, out, key, ylabel, title, all_runs=False):
    fig, ax = plt.subplots(figsize=(10, 4))
    if all_runs:
        for r in runs:
            if r["trace"].get("s_m"):
                ax.plot(r["trace"]["s_m"], r["trace"][key], color=colour(r["strategy"]), alpha=0.25, linewidth=0.8)
    for strategy, run in medians:
        ax.plot(run["trace"]["s_m"], run["trace"][key], color=colour(strategy), linewidth=1.5,
                label=f"{strategy}, seed {run['seed']} (median)")
    if key == "speed_mps":
        for strategy, run in medians:
            stops = run.get("stops", [])
            ax.plot([e["s_m"] for e in stops], [0.0] * len(stops), "x", color=colour(strategy), markersize=9)
        for s in sorted(set(stop_lines(medians[0][1]).values())):
            ax.axvline(s, color="#d62728", linestyle=":", linewidth=0.8)
    ax.set_xlabel("distance along the route [m]")
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.legend()
    save(fig, out)


def figure_lanes(medians, out):
    fig, ax = plt.subplots(figsize=(10, 3))
    for k, (strategy, run) in enumerate(medians):
        offset = 0.04 * k  # two strategies on the same lane stay apart
        lanes = [lane + offset for lane in run["trace"]["lane_index"]]
        ax.step(run["trace"]["s_m"], lanes, where="post", color=colour(strategy), label=f"{strategy}, seed {run['seed']}")
        points = run.get("lane_change_points", [])
        ax.plot([e["s_m"] for e in points], [e["lane_index"] + offset for e in points], "o", color=colour(strategy))
    top = max(max(run["trace"]["lane_index"]) for _, run in medians)
    top = max(top, 1.0)
    ax.set_yticks(range(int(top) + 1), [f"lane {k}" + (" (right)" if k == 0 else "") for k in range(int(top) + 1)])
    ax.set_ylim(-0.4, top + 0.4)
    ax.set_xlabel("distance along the route [m]; dots: lane changes")
    ax.set_title("lane over distance, median runs")
    ax.legend()
    save(fig, out)


def save(fig, path):
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def spread(values):
    return (statistics.mean(values), statistics.stdev(values) if len(values) > 1 else 0.0)


def summary_rows(runs, strategies):
    base = {}
    rows = []
    for s in strategies:
        mine = [r for r in runs if r["strategy"] == s]
        cells = []
        for key, _, digits in METRICS:
            mean, sd = spread([float(r[key]) for r in mine])
            base.setdefault(key, mean)
            change = ""
            if s != strategies[0] and base[key] != 0 and key in ("mpge", "full_stops", "travel_time_s", "energy_kwh"):
                change = f" ({100.0 * (mean - base[key]) / abs(base[key]):+.1f} %)"
            cells.append(f"{mean:.{digits}f} ± {sd:.{digits}f}{change}")
        rows.append((s, len(mine), cells))
    return rows


PAIRED_FIGURES = {"mpge": ("MPGe", 1), "full_stops": ("full stops", 1), "travel_time_s": ("travel time [s]", 0)}


def paired_rows(paired):
    """Per strategy, one cell per figure: mean ± sd of the per-seed difference, its 95 % bootstrap interval,
    and the seeds better and worse."""
    rows = {}
    for p in paired:
        name, digits = PAIRED_FIGURES.get(p["figure"], (p["figure"], 2))
        cell = (f"{p['mean']:+.{digits}f} ± {p['sd']:.{digits}f} "
                f"[{p['interval_95_low']:+.{digits}f}, {p['interval_95_high']:+.{digits}f}] "
                f"(better on {p['better']} of {p['seeds']}, worse on {p['worse']})")
        rows.setdefault(p["strategy"], [p["strategy"], p["reference"]]).append(cell)
    return list(rows.values())


def table(headings, rows):
    head = "".join(f"<th>{html.escape(h)}</th>" for h in headings)
    body = "".join("<tr>" + "".join(f"<td>{html.escape(str(c))}</td>" for c in row) + "</tr>" for row in rows)
    return f"<table><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>"


CHECK_SCRIPT = """<script>
window.addEventListener('load', function () {
  var figures = document.querySelectorAll('img');
  var missing = [];
  figures.forEach(function (img) { if (!(img.naturalWidth > 0)) missing.push(img.getAttribute('src')); });
  var check = document.getElementById('figure-check');
  check.textContent = 'figures loaded: ' + (figures.length - missing.length) + ' of ' + figures.length +
      (missing.length ? ' (missing: ' + missing.join(', ') + ')' : '');
  check.className = missing.length ? 'bad' : 'good';
});
</script>"""


LANE_CHANGE_OUTCOMES = [  # key in lane_change_outcomes, heading
    ("completed", "completed"),
    ("gap_not_reachable", "gap not reachable"),
    ("called_off", "called off"),
    ("solver_failure", "solver failure"),
    ("safety_rule", "safety rule"),
]


def lane_change_rows(runs, strategies, total="lane_change_requests", outcomes="lane_change_outcomes"):
    rows = []
    for s in strategies:
        mine = [r for r in runs if r["strategy"] == s and not r["error"]]
        rows.append([s, sum(r[total] for r in mine)] +
                    [sum(r[outcomes][k] for r in mine) for k, _ in LANE_CHANGE_OUTCOMES])
    return rows


def stop_cause_rows(runs, strategies):
    rows = []
    for s in strategies:
        mine = [r for r in runs if r["strategy"] == s and not r["error"]]
        rows.append([s, sum(r["full_stops"] for r in mine)] + [sum(r["stops_by_cause"][k] for r in mine)
                                                              for k, _ in STOP_CAUSES])
    return rows


def scale_tables(experiment):
    """Per demand scale: the means, the seed-by-seed comparison and the stop causes."""
    parts = []
    strategies = experiment["strategies"]
    for scale in experiment["demand_scales"]:
        runs = [r for r in experiment["runs"] if r["demand_scale"] == scale]
        paired = [p for p in experiment["paired"] if p["demand_scale"] == scale]
        if len(experiment["demand_scales"]) > 1:
            parts.append(f"<h2>Demand scale {scale:g}</h2>")
        parts += [
            "<h3>Mean ± spread per strategy (change against the first)</h3>",
            table(["strategy", "runs"] + [h for _, h, _ in METRICS],
                  [[s, n] + c for s, n, c in summary_rows(runs, strategies)]),
            "<h3>Against the first, seed by seed (the same traffic): mean ± sd of the difference "
            "[95 % bootstrap interval]</h3>",
            table(["strategy", "against"] + [name for name, _ in PAIRED_FIGURES.values()], paired_rows(paired))
            if paired else "<p>One strategy: no seed-by-seed comparison.</p>",
            "<h3>What the full stops stopped for, all seeds (other lane passed: the most a lane choice could avoid)"
            "</h3>",
            table(["strategy", "full stops"] + [h for _, h in STOP_CAUSES], stop_cause_rows(runs, strategies)),
            "<h3>How the lane-change requests of the lane selector ended, all seeds</h3>",
            table(["strategy", "requests"] + [h for _, h in LANE_CHANGE_OUTCOMES], lane_change_rows(runs, strategies)),
            "<h3>How the lane changes the planner started ended, all seeds</h3>",
            table(["strategy", "started"] + [h for _, h in LANE_CHANGE_OUTCOMES],
                  lane_change_rows(runs, strategies, "lane_changes_committed", "committed_outcomes")),
        ]
    return parts


def write_page(experiment, figures, out, command):
    runs = experiment["runs"]
    per_run = [[r["strategy"], f"{r['demand_scale']:g}", r["seed"]] + [f"{float(r[k]):.{d}f}" for k, _, d in METRICS]
               for r in runs]
    parts = [
        "<!DOCTYPE html><html><head><meta charset='utf-8'><title>vil experiment report</title>",
        "<style>body{font-family:sans-serif;max-width:1200px;margin:2em auto;color:#222}"
        "table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #ccc;padding:3px 8px;text-align:right}"
        "img{max-width:100%;border:1px solid #eee}.good{color:#2a7a2a}.bad{color:#b00;font-weight:bold}</style>",
        "</head><body>",
        "<h1>Energy-efficient lane changes: baseline against proposed</h1>",
        f"<p>Made by <code>{html.escape(command)}</code>. A full stop: below 0.5 m/s for at least 1 s. "
        "MPGe from the fuel and battery energy measured on CAN (1 US gallon = 33.7 kWh); kWh (model): the same "
        "trajectory under the paper's two-parameter model.</p>",
        "<p id='figure-check' class='bad'>figures not checked (the page's script did not run)</p>",
    ] + scale_tables(experiment) + [
        "<h2>Per run</h2>",
        table(["strategy", "demand scale", "seed"] + [h for _, h, _ in METRICS], per_run),
    ]
    for name, caption in figures:
        parts.append(f"<h2>{html.escape(caption)}</h2><img src='{name}' alt='{html.escape(caption)}'>")
    parts += [CHECK_SCRIPT, "</body></html>"]
    with open(os.path.join(out, "index.html"), "w") as f:
        f.write("\n".join(parts))


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("dir", help="the experiment's folder (its --record DIR)")
    p.add_argument("--out", help="where the page goes (default DIR/report)")
    p.add_argument("--command", default="vil experiment", help="the command that made the runs, for the page")
    a = p.parse_args()
    out = a.out or os.path.join(a.dir, "report")
    os.makedirs(out, exist_ok=True)
    experiment = load_experiment(a.dir)
    strategies = experiment["strategies"]
    scales = experiment["demand_scales"]
    shown = 1.0 if 1.0 in scales else scales[0]
    runs = [r for r in experiment["runs"] if r["demand_scale"] == shown]
    medians = [(s, median_run(runs, s)) for s in strategies if median_run(runs, s) is not None]
    if not medians:
        fail(f"no run in {a.dir} has a trace")
    figures = [
        ("mpge.png", "(a) MPGe per run"),
        ("time_space.png", "(b) Time-space diagram of the median runs, with the red intervals and the full stops"),
        ("speed_distance.png", "(b) Speed over distance, median runs (x: full stops; dotted: stop lines)"),
        ("energy_distance.png", "(c) Cumulative energy over distance (faint: every run)"),
        ("lane_distance.png", "(d) Lane over distance, with the lane-change points"),
    ]
    figure_mpge(runs, strategies, os.path.join(out, figures[0][0]))
    figure_time_space(medians, os.path.join(out, figures[1][0]))
    figure_over_distance(medians, runs, os.path.join(out, figures[2][0]), "speed_mps", "speed [m/s]",
                         "speed over distance, median runs")
    figure_over_distance(medians, runs, os.path.join(out, figures[3][0]), "energy_kwh", "energy [kWh]",
                         "cumulative energy measured on CAN", all_runs=True)
    figure_lanes(medians, os.path.join(out, figures[4][0]))
    if len(scales) > 1:
        figures.append(("demand.png", "(e) Against the first strategy, seed by seed, across the demand scales"))
        figure_demand(experiment, os.path.join(out, figures[5][0]))
    write_page(experiment, figures, out, a.command)
    print(f"report: {os.path.join(out, 'index.html')}")


if __name__ == "__main__":
    main()
