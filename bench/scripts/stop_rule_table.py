#!/usr/bin/env python3
"""Validation of the stop rules (docs/STOPPING.md): where each candidate rule would have stopped a
run, and whether the packing there equals the packing at the time cap.

    stop_rule_table.py RUN_DIR [RUN_DIR ...]

Each RUN_DIR is a `dempack pack` folder of a run that went to its cap with the rules off, writing a
structure.csv row at every check step (`--set output.structure_every_steps=100000`, the default
`run.stop_check_every_steps`). A rule is met at the first row after the free-fall time where its
ratio has been below the threshold for N consecutive rows: exactly what `dempack pack` decides at
run time from the same numbers (both come from dempack::equilibrium at that step).

Prints a Markdown table: per rule, the stop time of each run, and the largest difference over the
runs of the bed porosity, coordination number and RDF first peak between the stop and the cap,
beside the seed-to-seed spread of those quantities at the cap (sample standard deviation over the
runs). A rule passes when every difference is below the spread.
"""
import csv
import json
import math
import statistics
import sys
from pathlib import Path

QUANTITIES = [("porosity", "porosity"), ("coordination_number", "Z"), ("rdf_first_peak_r_over_d", "RDF peak r/d")]

UFR, KE, SPEED = "unbalanced_force_ratio", "kinetic_energy_ratio", "mean_speed_m_s"
# ([(column, threshold), ...] all below at once, consecutive rows). The mean-speed rows are the
# paper's rule for reference (dempack pack tests it every 100 steps, here at the rows only).
RULES = [
    ([(SPEED, 1e-8)], 1),
    ([(SPEED, 1e-7)], 3),
    ([(UFR, 1e-2)], 3),
    ([(UFR, 1e-3)], 3),
    ([(UFR, 1e-4)], 3),
    ([(KE, 1e-3)], 3),
    ([(KE, 1e-4)], 3),
    ([(KE, 1e-4)], 5),
    ([(KE, 1e-5)], 3),
    ([(UFR, 1e-3), (KE, 1e-4)], 3),
    ([(UFR, 1e-3), (KE, 1e-4)], 5),
]
NAMES = {UFR: "unbalanced force", KE: "KE ratio", SPEED: "mean speed"}


def read_run(folder):
    folder = Path(folder)
    with open(folder / "structure.csv", newline="") as f:
        rows = [{k: float(v) for k, v in r.items()} for r in csv.DictReader(f)]
    summary = json.loads((folder / "summary.json").read_text())
    if not rows:
        sys.exit(f"{folder}/structure.csv: no rows")
    return rows, summary["stop_rule"]["min_time"], summary


def first_stop(rows, min_time, conditions, consecutive):
    streak = 0
    for r in rows:
        ok = r["time_s"] >= min_time and all(r[c] < t for c, t in conditions)
        streak = streak + 1 if ok else 0
        if streak >= consecutive:
            return r
    return None


def fmt(x, digits=3):
    return "-" if x is None or (isinstance(x, float) and math.isnan(x)) else f"{x:.{digits}g}"


def main(argv):
    if len(argv) < 2:
        sys.exit(__doc__)
    runs = [read_run(d) for d in argv[1:]]
    finals = [rows[-1] for rows, _, _ in runs]
    spread = {q: statistics.stdev([f[q] for f in finals]) if len(finals) > 1 else math.nan for q, _ in QUANTITIES}
    cap = max(f["time_s"] for f in finals)
    print(f"Runs: {len(runs)} ({', '.join(Path(d).name for d in argv[1:])}), cap t = {fmt(cap)} s.\n")
    print("At the cap (mean over runs; seed-to-seed spread = sample standard deviation):\n")
    print("| quantity | mean at the cap | spread |\n|---|---|---|")
    for q, name in QUANTITIES:
        print(f"| {name} | {fmt(statistics.mean(f[q] for f in finals), 5)} | {fmt(spread[q], 2)} |")
    print()
    header = "| rule | stop time per run (s) | steps saved | " + " | ".join(
        f"max abs d{name} (spread {fmt(spread[q], 2)})" for q, name in QUANTITIES) + " | passes |"
    print(header)
    print("|" + "---|" * (4 + len(QUANTITIES)))
    for conditions, consecutive in RULES:
        name = " and ".join(f"{NAMES[c]} < {t:g}" for c, t in conditions) + f", {consecutive} in a row"
        stops = [first_stop(rows, t0, conditions, consecutive) for rows, t0, _ in runs]
        times = ", ".join(fmt(s["time_s"]) if s else "never" for s in stops)
        if any(s is None for s in stops):
            print(f"| {name} | {times} | - |" + " - |" * len(QUANTITIES) + " - |")
            continue
        saved = 1 - statistics.mean(s["time_s"] for s in stops) / cap
        diffs = {q: max(abs(s[q] - f[q]) for s, f in zip(stops, finals)) for q, _ in QUANTITIES}
        passes = all(diffs[q] <= spread[q] for q, _ in QUANTITIES)
        cells = " | ".join(fmt(diffs[q], 2) for q, _ in QUANTITIES)
        print(f"| {name} | {times} | {saved:.0%} | {cells} | "
              f"{'yes' if passes else 'no'} |")


if __name__ == "__main__":
    main(sys.argv)
