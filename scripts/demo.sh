#!/usr/bin/env bash
# Sets up a fresh Debian 12 machine (packages, data/), builds Aura and runs
# the main job: the CT head rendered headless, a camera orbit written as PNG
# frames into out/demo/. Extra arguments go to aura-volume.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build="${AURA_BUILD_DIR:-$root/build}"
bash "$root/scripts/setup.sh"
bash "$root/scripts/build.sh"
out="$root/out/demo"
rm -rf "$out"
"$build/apps/aura-volume" --config "$root/config/aura.cfg" --volume "$root/data/ct-head.mhd" \
  --tf ct-bone --frames 12 --size 512x512 --out "$out" "$@"
echo "demo: frames in $out"
