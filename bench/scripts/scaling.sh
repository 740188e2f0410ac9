#!/usr/bin/env bash
# OpenMP scaling of one process on the 45,000-sphere dense bed (issue 10 item 6): `dempack bench
# --tile 2 5` with 1, 2, 4, ... threads, in rounds that cycle through the thread counts so that a
# machine whose speed drifts affects every count alike.
#   bench/scripts/scaling.sh [BUILD_DIR] [ROUNDS] [THREADS...] [-- BENCH_ARGS...]
# BUILD_DIR holds bin/dempack (default build/release); ROUNDS default 3; THREADS default
# "1 2 4 8 12 16", capped at the machine's cores; BENCH_ARGS go to every run (default
# --tile 2 5 --steps 1000). Threads are pinned one per core (OMP_PLACES=cores, OMP_PROC_BIND=close).
# Prints one line per run, then a table: median particle-steps/s per thread count, speed-up over one
# thread and parallel efficiency; and checks that every run ended in the same state_checksum (the
# same bits on any thread count), failing otherwise.
# On a machine without dempack's run-time libraries (libgomp, libtomlplusplus), put copies in a
# folder and name it in DEMPACK_LIBS: it is prepended to LD_LIBRARY_PATH.
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
build="$root/build/release"
rounds=3
if [ $# -gt 0 ] && [ "$1" != "--" ]; then build="$1"; shift; fi
if [ $# -gt 0 ] && [ "$1" != "--" ]; then rounds="$1"; shift; fi
threads=()
while [ $# -gt 0 ] && [ "$1" != "--" ]; do threads+=("$1"); shift; done
[ $# -gt 0 ] && [ "$1" = "--" ] && shift
bench_args=("$@")
[ ${#bench_args[@]} -eq 0 ] && bench_args=(--tile 2 5 --steps 1000)
dempack="$build/bin/dempack"
[ -x "$dempack" ] || { echo "no $dempack: build first (cmake --preset release && cmake --build --preset release)" >&2; exit 2; }
[[ "$rounds" =~ ^[1-9][0-9]*$ ]] || { echo "ROUNDS = $rounds: must be a whole number >= 1" >&2; exit 2; }
cores=$(nproc)
if [ ${#threads[@]} -eq 0 ]; then
  for t in 1 2 4 8 12 16; do [ "$t" -le "$cores" ] && threads+=("$t"); done
fi
for t in "${threads[@]}"; do
  [[ "$t" =~ ^[1-9][0-9]*$ ]] || { echo "THREADS: $t is not a whole number >= 1" >&2; exit 2; }
done
[ -n "${DEMPACK_LIBS:-}" ] && export LD_LIBRARY_PATH="$DEMPACK_LIBS${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
export OMP_PLACES=cores OMP_PROC_BIND=close
python=$(command -v /usr/bin/python3 || command -v python3)
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

echo "# $(date -u +%FT%TZ) $(uname -n), $cores cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //')"
echo "# $dempack bench ${bench_args[*]}, threads ${threads[*]}, $rounds round(s)"
for r in $(seq "$rounds"); do
  for t in "${threads[@]}"; do
    "$dempack" bench --threads "$t" "${bench_args[@]}" > "$work/out.json"
    "$python" - "$work/out.json" "$r" "$t" <<'EOF' | tee -a "$work/runs"
import json, sys
d = json.load(open(sys.argv[1]))
print(sys.argv[2], sys.argv[3], d["particle_steps_per_second"], d["state_checksum"], d["particles"])
EOF
  done
done

"$python" - "$work/runs" <<'EOF'
import statistics, sys
rows = [line.split() for line in open(sys.argv[1])]
by = {}
for _, t, rate, checksum, n in rows:
    by.setdefault(int(t), []).append(float(rate))
one = statistics.median(by[min(by)]) * 1.0
base = min(by)
print(f"\n{rows[0][4]} spheres; medians over the rounds (particle-steps/s):")
print("| threads | median | min | max | speed-up over " + str(base) + " | efficiency |")
print("|---|---|---|---|---|---|")
for t in sorted(by):
    m = statistics.median(by[t])
    s = m / one
    print(f"| {t} | {m:.3g} | {min(by[t]):.3g} | {max(by[t]):.3g} | {s:.2f} | {s * base / t:.2f} |")
checksums = sorted({row[3] for row in rows})
if len(checksums) != 1:
    print(f"FAIL: the runs ended in {len(checksums)} different states: {' '.join(checksums)}")
    sys.exit(1)
print(f"every run ended in state_checksum {checksums[0]}")
EOF
