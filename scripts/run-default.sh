#!/usr/bin/env bash
# The main job: builds dempack (release) and runs the default packing with its analysis.
# Extra arguments go to `dempack pack` (e.g. --preset paper, --out DIR, --set key=value).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release -j "$(nproc)" --target dempack_cli
# --force: rerunning the main job replaces its earlier results in runs/default (nothing else).
# Not with --resume (`scripts/run-default.sh --resume runs/default`), which continues that run from
# its checkpoint: --force would throw the checkpoint away, and pack refuses the two together.
for arg in "$@"; do
  case "$arg" in --resume | --resume=*) exec build/release/bin/dempack pack "$@" ;; esac
done
exec build/release/bin/dempack pack --force "$@"
