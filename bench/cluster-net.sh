#!/usr/bin/env bash
# Sort-last sessions on an emulated cluster with shaped links: one network
# namespace per slave, one for the display server and one for the master
# (scripts/netns-cluster.sh), every link shaped with HTB to 100 Mbit/s and
# 1 Gbit/s; every mode for n = 2, 4, 8 at 512x512 on the CT head and on it
# resampled to 256^3. Writes OUT/cluster-net.md: fps, the bytes on the busiest
# link per frame and the model's bytes / bandwidth for each cell
# (bench/cluster-net.py says how). Needs root (network namespaces, tc).
#
#   bench/cluster-net.sh [--rates "100mbit 1gbit"] [--ranks "2 4 8"] [--modes "..."] [--scenes "ct 256"]
#                        [--frames 8] [--warmup 3] [--sets "SortLast.sparse=rle"] [--label NAME]
#                        [--build build] [--out out/cluster-net]
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"
source bench/lib.sh
build=$(build_from_args "$@")
reason=$(bash scripts/netns-cluster.sh check tc python3) || { echo "cluster-net: skipped: $reason"; exit 0; }
require_binaries cluster-net "$build" aura-ars aura-volume aura-slave aura-display
[ -f data/ct-head.mhd ] || bash scripts/setup.sh
exec python3 bench/cluster-net.py "$@"
