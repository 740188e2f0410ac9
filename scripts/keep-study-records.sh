#!/usr/bin/env bash
# Copies the records of a study's finished runs (the files its report reads) into an archive
# folder, without checkpoints, snapshots or particle files, so that the study can be resumed on
# another machine, or in a later session on one whose run folders do not survive.
#
#   scripts/keep-study-records.sh STUDY_FOLDER ARCHIVE_FOLDER
#
# A run counts as finished when its summary.json names a stop reason other than "signal" (the
# study's own test, study::read_run). To resume from an archive: copy ARCHIVE_FOLDER/* into the
# study folder and start the same `dempack study` command; it skips every finished run.
set -euo pipefail
if [ $# -ne 2 ]; then
  echo "usage: $0 STUDY_FOLDER ARCHIVE_FOLDER" >&2
  exit 2
fi
study=$1 archive=$2
[ -d "$study/scenarios" ] || { echo "keep-study-records: $study/scenarios: no such folder" >&2; exit 1; }
# summary.json last: it is what marks a kept run as complete (a copy stopped half way, a full disk
# or a Ctrl-C, is then copied again by the next call, not taken as kept).
files=(scenario.toml rdf.csv coordination_distribution.csv force_distribution_pair.csv
       force_distribution_wall.csv net_force_distribution.csv summary.json)
# One archive per study: the quick, reduced and full studies name their runs alike, and records of
# one kept over another's would be refused, or worse mixed, when the archive is resumed.
if [ -f "$study/study.toml" ] && [ -f "$archive/study.toml" ] && ! cmp -s "$study/study.toml" "$archive/study.toml"; then
  echo "keep-study-records: $archive holds the records of another study (its study.toml differs from" \
       "$study/study.toml): choose another archive folder" >&2
  exit 1
fi
mkdir -p "$archive/scenarios"
[ -f "$study/study.toml" ] && cp "$study/study.toml" "$archive/"
kept=0
for run in "$study"/scenarios/*/; do
  name=$(basename "$run")
  summary="$run/summary.json"
  [ -f "$summary" ] || continue
  # An interrupted run writes a summary too; only a run that stopped by a rule is finished.
  grep -q '"stop_reason": *"signal"' "$summary" && continue
  grep -q '"analysis"' "$summary" || continue
  [ -f "$archive/scenarios/$name/summary.json" ] && cmp -s "$summary" "$archive/scenarios/$name/summary.json" && continue
  mkdir -p "$archive/scenarios/$name"
  rm -f "$archive/scenarios/$name/summary.json"   # until the others are copied: not yet kept
  for f in "${files[@]}"; do
    if [ -f "$run/$f" ]; then cp "$run/$f" "$archive/scenarios/$name/"; fi
  done
  kept=$((kept + 1))
done
echo "keep-study-records: $kept new or changed run(s) kept in $archive/scenarios ($(ls "$archive/scenarios" | wc -l) in all)"
