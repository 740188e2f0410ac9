#!/usr/bin/env bash
# Every measurement of issue 10 on this machine, one after the other, into one folder: side by side
# with LIGGGHTS and LAMMPS, two threads against one (Hertz; Hertz + sJKR + vdW), cost against size
# (4500, 45,000, 450,000 spheres on 1 and 2 threads), and the time to a settled paper bed (Hertz and
# Hooke, 2 threads). BENCHMARKS.md, "The same measurements on an Intel machine", is its output.
#   bench/scripts/issue10_all.sh [BUILD_DIR] [OUT_DIR]
# BUILD_DIR holds bin/dempack (default build/release); OUT_DIR (default a new folder under /tmp)
# gets one file per measurement. About 55 minutes on a 2-core machine, most of it the two paper
# beds. Run it alone: anything else on the machine makes the timings meaningless.
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
build="${1:-$root/build/release}"
out="${2:-$(mktemp -d /tmp/issue10.XXXXXX)}"
dempack="$build/bin/dempack"
[ -x "$dempack" ] || { echo "no $dempack: build first (cmake --preset release && cmake --build --preset release)" >&2; exit 2; }
mkdir -p "$out"
cd "$root"
stamp() { echo "== $1 $(date -u +%FT%TZ)" | tee -a "$out/log.txt"; }
"$dempack" version > "$out/version.txt" 2>&1 || true
lscpu > "$out/lscpu.txt"
stamp side_by_side
bench/scripts/side_by_side.sh "$build" 10000 2 > "$out/side_by_side.txt" 2>&1
stamp two_threads
bench/scripts/two_threads.sh "$build" 7 -- --steps 20000 > "$out/two_threads_hertz.txt" 2>&1
bench/scripts/two_threads.sh "$build" 7 -- --cohesion sjkr+vdw --steps 20000 > "$out/two_threads_sjkr_vdw.txt" 2>&1
stamp sizes
for round in 1 2 3; do
  for tile in "1 1 2000" "2 5 2000" "10 10 200"; do
    set -- $tile
    for threads in 1 2; do
      "$dempack" bench --tile "$1" "$2" --steps "$3" --threads "$threads" > "$out/size_${1}x${2}_t${threads}_r${round}.json"
    done
  done
done
stamp paper
/usr/bin/time -v "$dempack" pack --preset paper --threads 2 --force --out "$out/paper_hertz" > "$out/paper_hertz.log" 2>&1
/usr/bin/time -v "$dempack" pack --preset paper --threads 2 --force --out "$out/paper_hooke" \
  --set model.normal=hooke --set model.cohesion=sjkr > "$out/paper_hooke.log" 2>&1
stamp done
tail -n 1 "$out"/two_threads_*.txt
grep -h "Elapsed" "$out"/paper_*.log
echo "results in $out"
