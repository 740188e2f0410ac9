#!/usr/bin/env bash
# dempack against LIGGGHTS 3.8 (Debian's `liggghts`) from one identical initial state.
#
#   bench/scripts/compare_liggghts.sh [--build DIR] [--out DIR] [--steps N] [--tolerance T]
#                                     [--no-packing] [--no-trajectory] [--seeds "1 2 3"]
#
# 1. Trajectories: 294 spheres (R 72..78 um, Table 1 iron) in a small box of six walls, with random
#    velocities and spins (liggghts_compare.py make_start), run for N steps (default 100000) of
#    dt = 1e-8 s by both codes: Hertz and Hooke, each without and with sJKR (k = K_TRAJ J/m^3, large
#    enough to matter in a collision). dempack runs with model.keep_history_until_rebuild = true
#    (LIGGGHTS 3.8's history semantics) and the same skin (rebuild at half the skin, every step
#    checked). Table: the largest |dx| / R and |d omega| after 1000, 10000, 100000 steps; and, for
#    scale, the same between dempack and dempack started with every coordinate moved by one ulp
#    (the round-off twin): contact chaos amplifies any round-off difference at that rate, while a
#    contact-law difference would make dempack-LIGGGHTS jump far above the twin.
#    With --tolerance T, the exit status is 1 unless every case's |dx| / R after 1000 steps is
#    below T (the ctest uses 1e-9).
# 2. Packing statistics: `dempack pack`'s default scenario (1000 x 75 um, seeds 1 2 3), Hertz +
#    sJKR (Table 1's k = 0.28 J/m^3, LIGGGHTS' units; no vdW: LIGGGHTS has none), stiffness softened
#    Y_SOFT and dt = DT_SOFT in both codes, both run to the default scenario's cap t = 0.03 s, both
#    final dumps analysed by `dempack analyze`; mean and 95% CI (Student t) over the seeds.
#
# Every run is single-threaded (dempack --threads 1, one LIGGGHTS process, OMP_NUM_THREADS=1) and
# niced. Exit status 77 when liggghts is not installed (the ctest turns it into a skip), 2 on usage.
# Tables go to stdout and to OUT/trajectory.md, OUT/packing.md (OUT default: a fresh temp folder).
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
build="$root/build/release"
out=""
steps=100000
tolerance=""
do_packing=1
do_trajectory=1
seeds="1 2 3"
while [ $# -gt 0 ]; do
  case "$1" in
    --build) build="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --steps) steps="$2"; shift 2 ;;
    --tolerance) tolerance="$2"; shift 2 ;;
    --no-packing) do_packing=0; shift ;;
    --no-trajectory) do_trajectory=0; shift ;;
    --seeds) seeds="$2"; shift 2 ;;
    *) echo "unknown argument: $1" >&2; exit 2 ;;
  esac
done
dempack="$build/bin/dempack"
py="$root/bench/scripts/liggghts_compare.py"
[ -x "$dempack" ] || { echo "no $dempack: build first (cmake --preset release && cmake --build --preset release)" >&2; exit 2; }
command -v liggghts >/dev/null || { echo "liggghts not found: apt-get install -y liggghts" >&2; exit 77; }
[ -n "$out" ] || out="$(mktemp -d)"
mkdir -p "$out"
export OMP_NUM_THREADS=1

K_TRAJ=3e8          # J/m^3: sJKR ~ half the elastic force at the peak of a 0.1 m/s collision
SKIN_TRAJ=1.5e-5    # m, 0.2 R (dempack's default fraction)
Y_SOFT=2e8          # Pa: Table 1's 200 GPa / 1000
DT_SOFT=2e-7        # s: 0.078 of the softened Rayleigh time, ~55 steps per Hertz collision
T_PACK=0.03         # s: the default scenario's time cap
SKIN_PACK=1.5e-5    # m, 0.2 R

run_liggghts() {   # dir data model sjkr k Y dt steps every skin box(6)
  local dir=$1 data=$2 model=$3 sjkr=$4 k=$5 Y=$6 dt=$7 n=$8 every=$9 skin=${10}
  shift 10
  (cd "$dir" && nice -n 10 liggghts -in "$root/bench/scripts/compare.liggghts" -log liggghts.log -screen none \
      -var data "$data" -var model "$model" -var sjkr "$sjkr" -var k "$k" -var Y "$Y" -var dt "$dt" \
      -var steps "$n" -var every "$every" -var skin "$skin" -var dump "liggghts.*.dump" \
      -var xlo "$1" -var xhi "$2" -var ylo "$3" -var yhi "$4" -var zlo "$5" -var zhi "$6")
  grep -m1 "Neighbor list builds" "$dir/liggghts.log" | awk '{print $NF}'
}

run_dempack() {   # dir bed velocities model cohesion k Y dt steps every skin
  local dir=$1 bed=$2 vel=$3 model=$4 coh=$5 k=$6 Y=$7 dt=$8 n=$9 every=${10} skin=${11}
  local extra=()
  [ -n "$vel" ] && extra=(--velocities "$vel")
  nice -n 10 "$dempack" bench --state "$bed" "${extra[@]}" --model "$model" --cohesion "$coh" --threads 1 \
      --steps "$n" --dt "$dt" --skin "$skin" --dump "$dir/dempack.*.dump" --dump-every "$every" \
      --set model.keep_history_until_rebuild=true --set material.cohesion_energy_density="$k" \
      --set material.young_modulus="$Y" > "$dir/dempack.json"
  /usr/bin/python3 -c 'import json, sys; print(json.load(open(sys.argv[1]))["neighbor_rebuilds"])' "$dir/dempack.json"
}

lver="$(dpkg-query -W -f '${Version}' liggghts 2>/dev/null || echo unknown)"
dver="$("$dempack" bench --help >/dev/null 2>&1; "$dempack" --version 2>/dev/null || echo unknown)"
header="date $(date -u +%Y-%m-%dT%H:%MZ); machine: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), $(grep -c ^processor /proc/cpuinfo) cores; LIGGGHTS (Debian liggghts) $lver; dempack $dver"
echo "$header"
fail=0

if [ "$do_trajectory" = 1 ]; then
  t="$out/trajectory"
  mkdir -p "$t"
  box=$(/usr/bin/python3 "$py" start "$t" --seed 1)
  /usr/bin/python3 "$root/bench/scripts/bed_to_liggghts.py" "$t/start.txt" "$t/start.data" --velocities "$t/velocities.txt"
  every=1000
  [ "$steps" -lt "$every" ] && every=$steps
  marks=""
  for m in 1000 10000 100000; do [ "$m" -le "$steps" ] && [ $((m % every)) = 0 ] && marks="$marks $m"; done
  [ -n "$marks" ] || marks=" $steps"
  {
    echo "Trajectories: 294 spheres, dt = 1e-8 s, Table 1 iron, sJKR k = $K_TRAJ J/m^3, skin $SKIN_TRAJ m; largest |x_dempack - x_LIGGGHTS| / R and |omega_dempack - omega_LIGGGHTS| (rad/s) over all spheres"
    echo
    printf '| case | step | max dx/R | max d omega (rad/s) | max omega (rad/s) | rebuilds LIGGGHTS / dempack | twin: max dx/R | twin: max d omega (rad/s) |\n| --- | --- | --- | --- | --- | --- | --- | --- |\n'
  } > "$out/trajectory.md"
  for case in "hertz none" "hertz sjkr" "hooke none" "hooke sjkr"; do
    set -- $case
    c="$t/$1_$2"
    mkdir -p "$c"
    sjkr=0
    [ "$2" = sjkr ] && sjkr=1
    k=0.28
    [ "$2" = sjkr ] && k=$K_TRAJ
    # shellcheck disable=SC2086
    lb=$(run_liggghts "$c" ../start.data "$1" "$sjkr" "$k" 2.0e11 1e-8 "$steps" "$every" "$SKIN_TRAJ" $box)
    db=$(run_dempack "$c" "$t/start.txt" "$t/velocities.txt" "$1" "$2" "$k" 2e11 1e-8 "$steps" "$every" "$SKIN_TRAJ")
    mkdir -p "$c/twin"
    run_dempack "$c/twin" "$t/start_ulp.txt" "$t/velocities.txt" "$1" "$2" "$k" 2e11 1e-8 "$steps" "$every" "$SKIN_TRAJ" >/dev/null
    for m in $marks; do
      j=$(/usr/bin/python3 "$py" diff "$c/dempack.$m.dump" "$c/liggghts.$m.dump")
      row=$(/usr/bin/python3 -c 'import json, sys; d = json.loads(sys.argv[1]); print("%.3g | %.3g | %.3g" % (d["max_dx_over_r"], d["max_domega"], d["max_omega"]))' "$j")
      j=$(/usr/bin/python3 "$py" diff "$c/dempack.$m.dump" "$c/twin/dempack.$m.dump" --same-ids)
      twin=$(/usr/bin/python3 -c 'import json, sys; d = json.loads(sys.argv[1]); print("%.3g | %.3g" % (d["max_dx_over_r"], d["max_domega"]))' "$j")
      echo "| $1 + $2 | $m | $row | $lb / $db | $twin |" >> "$out/trajectory.md"
    done
    for f in "$c"/dempack.*.dump; do
      m=${f##*/dempack.}; m=${m%.dump}
      printf '%s %s\n' "$m" "$(/usr/bin/python3 "$py" diff "$f" "$c/liggghts.$m.dump")"
    done | sort -n > "$c/growth.txt"
    for f in "$c"/dempack.*.dump; do
      m=${f##*/dempack.}; m=${m%.dump}
      printf '%s %s\n' "$m" "$(/usr/bin/python3 "$py" diff "$f" "$c/twin/dempack.$m.dump" --same-ids)"
    done | sort -n > "$c/growth_twin.txt"
    if [ -n "$tolerance" ]; then
      first=$(echo $marks | awk '{print $1}')
      ok=$(/usr/bin/python3 -c 'import json, sys; print(int(json.loads(sys.argv[1])["max_dx_over_r"] < float(sys.argv[2])))' \
          "$(/usr/bin/python3 "$py" diff "$c/dempack.$first.dump" "$c/liggghts.$first.dump")" "$tolerance")
      [ "$ok" = 1 ] || { echo "FAIL: $1 + $2: max dx/R after $first steps is not below $tolerance" >&2; fail=1; }
    fi
  done
  cat "$out/trajectory.md"
fi

if [ "$do_packing" = 1 ]; then
  p="$out/packing"
  mkdir -p "$p"
  n=$(/usr/bin/python3 -c "print(round($T_PACK / $DT_SOFT))")
  for s in $seeds; do
    d="$p/seed$s"
    mkdir -p "$d/dempack" "$d/liggghts"
    "$dempack" bench --write-start "$d/start.txt" --set particles.seed="$s" > "$d/start.json"
    /usr/bin/python3 "$root/bench/scripts/bed_to_liggghts.py" "$d/start.txt" "$d/start.data"
    box=$(awk '/^# box/ {print $3, $4, $5, $6, $7, $8}' "$d/start.txt")
    # shellcheck disable=SC2086
    run_liggghts "$d/liggghts" ../start.data hertz 1 0.28 "$Y_SOFT" "$DT_SOFT" "$n" "$n" "$SKIN_PACK" $box >/dev/null
    run_dempack "$d/dempack" "$d/start.txt" "" hertz sjkr 0.28 "$Y_SOFT" "$DT_SOFT" "$n" "$n" "$SKIN_PACK" >/dev/null
    for code in dempack liggghts; do
      # shellcheck disable=SC2086
      "$dempack" analyze "$d/$code/$code.$n.dump" --box $(echo $box | awk '{print $1, $2, $3, $4, $5, $6}') \
          --gravity 0 0 -9.81 --no-particles --out "$d/$code/analysis" > /dev/null 2> "$d/$code/analysis.txt"
    done
  done
  /usr/bin/python3 "$py" packing-table "$p" "$seeds" > "$out/packing.md"
  cat "$out/packing.md"
fi
echo "results in $out"
exit "$fail"
