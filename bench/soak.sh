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
source bench/lib.sh
build=$(build_from_args "$@")
require_binaries soak "$build" aura-launch aura-ars aura-volume aura-slave aura-display
[ -f data/mri-head.nii.gz ] || bash scripts/setup.sh
exec python3 bench/soak.py "$@"
