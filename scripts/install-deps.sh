#!/usr/bin/env bash
# Installs what dempack needs on Debian 12, as root (or through sudo). Idempotent: it asks apt only
# for the packages that are missing, so a machine that has everything is left untouched.
set -euo pipefail
packages=(cmake g++ make libeigen3-dev doctest-dev libbenchmark-dev libtomlplusplus-dev libomp-dev python3 python3-vtk9 python3-matplotlib)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0
echo "install-deps: installing ${missing[*]}" >&2
SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO=sudo
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
