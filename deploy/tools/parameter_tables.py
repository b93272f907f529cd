#!/usr/bin/env python3
"""The parameter table of each process's README, made by the process itself.

Each process prints its table with --print-parameters: the keys its
configuration reader read and checked, with their ranges, the shipped
YAML's values and its comments. This script writes those tables into the
READMEs between their markers, or (--check) fails naming every table that
differs from what the process prints, so that a table cannot drift from
the reader.

    deploy/tools/parameter_tables.py --bin-dir build/bin           # rewrite the tables
    deploy/tools/parameter_tables.py --bin-dir build/bin --check   # what ctest runs
"""
import argparse
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
TABLES = [  # process, README it is listed in
    ("vil-twin", "twin_env/README.md"),
    ("vil-rsu", "twin_env/README.md"),
    ("vil-spat-ingest", "twin_env/README.md"),
    ("vil-planner", "planner_pc/README.md"),
    ("vil-actuator", "actuator_unit/README.md"),
    ("vil-recorder", "deploy/vil/README.md"),
]


def markers(process):
    return f"<!-- parameters of {process}: made by deploy/tools/parameter_tables.py -->", "<!-- end of parameters -->"


def printed(bin_dir, process):
    r = subprocess.run([os.path.join(bin_dir, process), "--print-parameters"], capture_output=True, text=True,
                       timeout=60)
    if r.returncode != 0:
        sys.exit(f"{process} --print-parameters exited {r.returncode}:\n{r.stderr}")
    return r.stdout


def replace_block(text, process, table):
    begin, end = markers(process)
    if begin not in text:
        return None
    head, rest = text.split(begin, 1)
    if end not in rest:
        return None
    _, tail = rest.split(end, 1)
    return head + begin + "\n\n" + table + "\n" + end + tail


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--bin-dir", required=True)
    ap.add_argument("--check", action="store_true", help="fail if a README's table differs; write nothing")
    a = ap.parse_args()
    stale = []
    for process, readme in TABLES:
        path = os.path.join(ROOT, readme)
        with open(path, encoding="utf-8") as f:
            text = f.read()
        updated = replace_block(text, process, printed(a.bin_dir, process))
        if updated is None:
            sys.exit(f"{readme}: no table markers for {process} ({markers(process)[0]} ... {markers(process)[1]})")
        if updated != text:
            stale.append(f"{readme} ({process})")
            if not a.check:
                with open(path, "w", encoding="utf-8") as f:
                    f.write(updated)
    if a.check and stale:
        sys.exit("parameter tables that differ from what the processes print: " + ", ".join(stale) +
                 "\nrun deploy/tools/parameter_tables.py --bin-dir build/bin and commit the READMEs")
    print("parameter tables: " + ("all up to date" if not stale else "rewrote " + ", ".join(stale)))


if __name__ == "__main__":
    main()
