#!/usr/bin/env bash
# Two threads of one process against one thread, and against what the machine gives two
# independent processes: issue 10's item 2, measured in rounds that alternate the cases so that a
# machine whose speed drifts (a shared VM) affects them alike.
#   bench/scripts/two_threads.sh [BUILD_DIR] [ROUNDS] [-- BENCH_ARGS...]
# Each round runs `dempack bench` with --threads 1; then two --threads 1 processes at once; then
# --threads 2. BUILD_DIR holds bin/dempack (default build/release), ROUNDS default 5, BENCH_ARGS go
# to every run (e.g. -- --cohesion sjkr+vdw --steps 20000). Prints one line per round and the
# medians; "2 threads / two processes" is the part of the machine's two-core rate that one process
# gets. Time it alone: anything else running makes the numbers meaningless.
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
build="$root/build/release"
rounds=5
if [ $# -gt 0 ] && [ "$1" != "--" ]; then build="$1"; shift; fi
if [ $# -gt 0 ] && [ "$1" != "--" ]; then rounds="$1"; shift; fi
[ $# -gt 0 ] && [ "$1" = "--" ] && shift
dempack="$build/bin/dempack"
[ -x "$dempack" ] || { echo "no $dempack: build first (cmake --preset release && cmake --build --preset release)" >&2; exit 2; }
[[ "$rounds" =~ ^[1-9][0-9]*$ ]] || { echo "ROUNDS = $rounds: must be a whole number >= 1" >&2; exit 2; }
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

rate() {   # threads -> particle-steps/s of one `dempack bench` run
  "$dempack" bench --threads "$1" "${@:2}" |
    /usr/bin/python3 -c 'import json, sys; print(json.load(sys.stdin)["particle_steps_per_second"])'
}

for r in $(seq "$rounds"); do
  one=$(rate 1 "$@")
  rate 1 "$@" > "$work/a" & rate 1 "$@" > "$work/b" & wait
  two=$(rate 2 "$@")
  echo "$r $one $(cat "$work/a") $(cat "$work/b") $two" | tee -a "$work/rounds"
done | awk '{printf "round %d: 1 thread %.3g | two 1-thread processes %.3g + %.3g | 2 threads %.3g\n", $1, $2, $3, $4, $5}'

/usr/bin/python3 - "$work/rounds" <<'EOF'
import statistics, sys
rows = [list(map(float, line.split()[1:])) for line in open(sys.argv[1])]
one = statistics.median(r[0] for r in rows)
procs = statistics.median(r[1] + r[2] for r in rows)
two = statistics.median(r[3] for r in rows)
share = statistics.median(r[3] / (r[1] + r[2]) for r in rows)
print(f"medians over {len(rows)} rounds: 1 thread {one:.3g}, two processes together {procs:.3g} "
      f"({procs / one:.2f}x), 2 threads {two:.3g} ({two / one:.2f}x one thread; "
      f"2 threads / two processes, median of rounds: {share:.2f})")
EOF
