#!/usr/bin/env bash
# Sets up a fresh Debian 12 machine (packages, data/), builds Aura and runs
# the main job: a real sort-last render on localhost. aura-launch starts the
# ARS, 4 slaves, the display server and the master (aura-volume); each slave
# renders one brick of the CT head, the slaves composite by binary swap
# (config/aura.cfg, <SortLast mode>) and the display server writes the final frames of a
# camera orbit at 512x512 as PNGs into out/demo/. Extra arguments go to
# aura-launch before the master command (e.g. --set SortLast.mode=pipeline).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build="${AURA_BUILD_DIR:-$root/build}"
bash "$root/scripts/setup.sh"
bash "$root/scripts/build.sh"
out="$root/out/demo"
rm -rf "$out"
"$build/apps/aura-launch" -n 4 --config "$root/config/aura.cfg" --display --out "$out" "$@" -- \
  aura-volume --volume "$root/data/ct-head.mhd" --tf ct-bone --frames 12 --size 512x512
echo "demo: frames in $out"
