#!/usr/bin/env bash
# LIGGGHTS 3.8 and dempack on the same dense bed, same machine, same run: particle-steps per second.
#   bench/scripts/side_by_side.sh [BUILD_DIR] [STEPS] [REPEATS]
# BUILD_DIR holds bin/dempack (default build/release), STEPS per run (default 20000), each case is
# run REPEATS times (default 3) and the best rate is kept (other work on the machine only slows a
# run down). Needs Debian's `liggghts` (apt-get install -y liggghts) and, for two ranks, mpirun.
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
build="${1:-$root/build/release}"
steps="${2:-20000}"
repeats="${3:-3}"
dempack="$build/bin/dempack"
[ -x "$dempack" ] || { echo "no $dempack: build first (cmake --preset release && cmake --build --preset release)" >&2; exit 2; }
command -v liggghts >/dev/null || { echo "liggghts not found: apt-get install -y liggghts" >&2; exit 2; }
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
# Each normal law runs on the bed settled under it (BENCHMARKS.md): Hertz on dense_bed_4500, Hooke
# on dense_bed_4500_hooke.
/usr/bin/python3 "$root/bench/scripts/bed_to_liggghts.py" "$root/data/dense_bed_4500.txt" "$work/dense_bed_4500_hertz.data"
/usr/bin/python3 "$root/bench/scripts/bed_to_liggghts.py" "$root/data/dense_bed_4500_hooke.txt" "$work/dense_bed_4500_hooke.data"

best() { sort -g | tail -1; }

liggghts_rate() {   # model sjkr ranks skin
  local model=$1 sjkr=$2 ranks=$3 skin=$4 launcher=()
  [ "$ranks" -gt 1 ] && launcher=(mpirun --allow-run-as-root --oversubscribe -np "$ranks")
  for _ in $(seq "$repeats"); do
    (cd "$work" && "${launcher[@]}" liggghts -in "$root/bench/scripts/dense_bed.liggghts" -log none \
        -var model "$model" -var sjkr "$sjkr" -var steps "$steps" -var skin "$skin" -var data "dense_bed_4500_$model.data") |
      awk '/^Loop time of/ {print $12 * $9 / $4}'   # "Loop time of T on R procs for S steps with A atoms": A S / T
  done | best
}

dempack_rate() {   # model cohesion threads skin
  for _ in $(seq "$repeats"); do
    "$dempack" bench --model "$1" --cohesion "$2" --threads "$3" --skin "$4" --steps "$steps" |
      /usr/bin/python3 -c 'import json, sys; print(json.load(sys.stdin)["particle_steps_per_second"])'
  done | best
}

echo "machine: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), $(nproc) cores; steps $steps, best of $repeats"
printf '%-22s %-8s %14s %14s %8s\n' case skin_m liggghts dempack ratio
for skin in 1.5e-5 3.75e-5; do
  for case in "hertz 0 none" "hertz 1 sjkr" "hooke 1 sjkr"; do
    set -- $case
    for n in 1 2; do
      l=$(liggghts_rate "$1" "$2" "$n" "$skin")
      d=$(dempack_rate "$1" "$3" "$n" "$skin")
      printf '%-22s %-8s %14.4g %14.4g %8.2f\n' "$1+$3 x$n" "$skin" "$l" "$d" "$(/usr/bin/python3 -c "print($d / $l)")"
    done
  done
  d=$(dempack_rate hertz sjkr+vdw 1 "$skin")
  printf '%-22s %-8s %14s %14.4g %8s\n' "hertz+sjkr+vdw x1" "$skin" "(no vdW)" "$d" "-"
done
