#!/usr/bin/env bash
# Soak: one sort-last session of --frames frames (default 10,000) with 4
# slaves at 128x128; samples the RSS and open fds of every process every
# --interval seconds (default 3) and prints first/last/max per process;
# fails unless the session ends with 0 and every frame was written.
#
#   bench/soak.sh [--frames 10000] [--interval 3] [--build build] [--out out/soak]
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"
build=build
for ((i = 1; i <= $#; i++)); do
  [ "${!i}" != --build ] || { j=$((i + 1)); build=${!j}; }
done
for bin in aura-launch aura-ars aura-volume aura-slave aura-display; do
  [ -x "$build/apps/$bin" ] || { echo "soak: $build/apps/$bin missing: build Aura first (scripts/build.sh)" >&2; exit 1; }
done
[ -f data/mri-head.nii.gz ] || bash scripts/setup.sh
exec python3 bench/soak.py "$@"
