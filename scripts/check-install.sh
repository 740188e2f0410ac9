#!/usr/bin/env bash
# Installs dempack into a throw-away prefix and builds separate consumer projects against it with
# find_package(dempack CONFIG REQUIRED), then runs them:
#   1. installed without toml++ (find_package(tomlplusplus) disabled): cmake/consumer, the core
#      target dempack::dempack alone, builds and runs;
#   2. installed with toml++: cmake/consumer again, and cmake/consumer-scenario
#      (find_package(dempack COMPONENTS scenario), dempack::scenario) reading a TOML scenario.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
install_dempack() {   # $1: folder, then extra cmake arguments
  local dir=$1
  shift
  cmake -S "$root" -B "$dir/build" -DCMAKE_BUILD_TYPE=Release -DDEMPACK_BUILD_TESTS=OFF \
        -DDEMPACK_BUILD_EXAMPLES=OFF -DDEMPACK_BUILD_BENCHMARKS=OFF -DCMAKE_INSTALL_PREFIX="$dir/prefix" "$@" >/dev/null
  cmake --install "$dir/build" >/dev/null
}
build_and_run() {   # $1: consumer source folder, $2: prefix, $3: build folder, $4: executable
  cmake -S "$1" -B "$3" -DCMAKE_PREFIX_PATH="$2" -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build "$3" >/dev/null
  "$3/$4"
}

install_dempack "$work/core" -DCMAKE_DISABLE_FIND_PACKAGE_tomlplusplus=ON
if [ -e "$work/core/prefix/share/cmake/dempack/dempackScenarioTargets.cmake" ]; then
  echo "check-install: the scenario target was installed without toml++" >&2
  exit 1
fi
build_and_run "$root/cmake/consumer" "$work/core/prefix" "$work/core/consumer" consumer

install_dempack "$work/full"
build_and_run "$root/cmake/consumer" "$work/full/prefix" "$work/full/consumer" consumer
build_and_run "$root/cmake/consumer-scenario" "$work/full/prefix" "$work/full/consumer-scenario" scenario_consumer
