#!/usr/bin/env bash
# Soak: one sort-last session of --frames frames (default 10,000) with 4
# slaves at 128x128; samples the RSS and open fds of every process every
# --interval seconds (default 3) into OUT/samples.csv and prints, per
# process, both at start, at 10% of the frames and at the end, and "flat":
# RSS at the end at most 4 MiB over RSS at 10%, fds not more (each the
# least of 5 samples, so that a file open for one frame is no leak). Fails
# unless the session ends with 0, every process is flat and every frame
# 0..N-1 is written whole. SIGINT or SIGTERM stops it early, with a report.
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
