#!/usr/bin/env python3
"""Two dempack binaries side by side: the same `dempack bench` cases, alternating A and B run by
run, so that both see the same machine state; prints the median particle-steps/s of each and the
ratio B/A per case, the median of the ratios of consecutive A, B runs (which follows a machine whose
speed drifts between minutes better than the ratio of the medians does), and checks that both
give the same state_checksum. The order within a pair alternates (A B, B A, ...), so that neither
binary always runs second.

usage: ab_compare.py OLD_BINARY NEW_BINARY [--reps 5] [--steps 10000] [--threads 1,2]
Run it alone on the machine (another job on the cores makes every timing meaningless)."""
import argparse
import json
import statistics
import subprocess

CASES = [
    ("Hertz, dense", ["--model", "hertz"]),
    ("Hertz + sJKR + vdW, dense", ["--model", "hertz", "--cohesion", "sjkr+vdw"]),
    ("Hooke + sJKR, Hooke bed", ["--model", "hooke", "--cohesion", "sjkr"]),
]


def bench(binary, args, steps, threads):
    out = subprocess.run([binary, "bench", *args, "--steps", str(steps), "--threads", str(threads)],
                         check=True, capture_output=True, text=True).stdout
    d = json.loads(out)
    return d["particle_steps_per_second"], d["state_checksum"]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("old")
    ap.add_argument("new")
    ap.add_argument("--reps", type=int, default=5)
    ap.add_argument("--steps", type=int, default=10000)
    ap.add_argument("--threads", default="1,2")
    a = ap.parse_args()
    print("| case | threads | old median (particle-steps/s) | new median | new / old | median of paired new / old | checksums equal |")
    print("|---|---|---|---|---|---|---|")
    for threads in [int(t) for t in a.threads.split(",")]:
        for label, args in CASES:
            old, new, sums = [], [], set()
            for rep in range(a.reps):
                order = ((a.old, old), (a.new, new)) if rep % 2 == 0 else ((a.new, new), (a.old, old))
                for binary, store in order:
                    rate, checksum = bench(binary, args, a.steps, threads)
                    store.append(rate)
                    sums.add(checksum)
            mo, mn = statistics.median(old), statistics.median(new)
            paired = statistics.median(n / o for o, n in zip(old, new))
            print(f"| {label} | {threads} | {mo:.3e} | {mn:.3e} | {mn / mo:.3f} | {paired:.3f} | "
                  f"{'yes' if len(sums) == 1 else 'NO'} |", flush=True)


if __name__ == "__main__":
    main()
