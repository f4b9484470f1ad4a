#!/usr/bin/env bash
# Side by side: ParaView (pvbatch, IceT sort-last under mpirun) and Aura
# (aura-launch, sort-last slaves + display server) render the same camera
# orbit of the CT head at the same image size with K = 1, 2, 4 processes, at
# equal work: the same sample distance (the smallest voxel spacing: Aura's
# default sampling 1, ParaView's automatic one) and opacity unit, with
# shading off on both and then on on both.
# Writes OUT/compare.csv, OUT/compare.md and OUT/side-by-side-K-shadingS.png.
# Benchmark-only: needs ParaView (bench/setup-paraview.sh); without it it
# says so and exits 0 ("skipped"). bench/README.md explains the numbers.
#
#   bench/compare-paraview.sh [--ranks "1 2 4"] [--shading "off on"] [--frames 30] [--warmup 5] [--size 512]
#                             [--build build] [--out BUILD/bench/compare-paraview]
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"
source bench/lib.sh

ranks="1 2 4"
shadings="off on"
frames=30
warmup=5
size=512
build=build
out=""
while (($#)); do
  case "$1" in
    --ranks) ranks=$2; shift 2 ;;
    --shading) shadings=$2; shift 2 ;;
    --frames) frames=$2; shift 2 ;;
    --warmup) warmup=$2; shift 2 ;;
    --size) size=$2; shift 2 ;;
    --build) build=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    -h|--help) sed -n '2,14p' "$0"; exit 0 ;;
    *) echo "compare-paraview: unknown option $1 (see --help)" >&2; exit 2 ;;
  esac
done
out=${out:-$build/bench/compare-paraview}
total=$((warmup + frames))

for tool in pvbatch mpirun Xvfb; do
  if ! command -v "$tool" >/dev/null; then
    echo "compare-paraview: skipped: $tool is not installed (bench/setup-paraview.sh installs ParaView, Open MPI and Xvfb)"
    exit 0
  fi
done
# PIL for the side-by-side image: Debian's python3 (a python3 first in PATH may lack it).
python=/usr/bin/python3
"$python" -c "import PIL" 2>/dev/null || { echo "compare-paraview: skipped: $python has no PIL (python3-pil)"; exit 0; }
require_binaries compare-paraview "$build" aura-launch aura-volume aura-slave aura-ars aura-display
[ -f data/ct-head.mhd ] || bash scripts/setup.sh
mkdir -p "$out"

start_xvfb compare-paraview "$size" "$out"

cores=$(nproc)
load_before=$(uptime | sed 's/.*load average: //')
mpi=(mpirun --oversubscribe)
[ "$(id -u)" -ne 0 ] || mpi+=(--allow-run-as-root)
csv="$out/compare.csv"
echo "ranks,shading,paraview_ms,paraview_fps,aura_ms,aura_fps,aura_master_median_ms,ratio_aura_over_paraview" >"$csv"
commands=()
for shading in $shadings; do
shade=()
[ "$shading" = on ] && shade=(--shade)
for k in $ranks; do
  tag="$k-shading$shading"
  # llvmpipe threads per process: every core, as aura-launch gives its slaves.
  lp=$cores
  pv_cmd=(env LP_NUM_THREADS="$lp" DISPLAY="$xvfb_display" "${mpi[@]}" -np "$k" -x LP_NUM_THREADS -x DISPLAY
          pvbatch --force-offscreen-rendering bench/paraview/ct_orbit.py --volume data/ct-head.mhd --tf ct-bone
          --frames "$frames" --warmup "$warmup" --size "${size}x${size}" --json "$out/paraview-$tag.json"
          --png "$out/paraview-$tag.png" "${shade[@]}")
  echo "compare-paraview: K=$k, shading $shading: ParaView"
  "${pv_cmd[@]}" >"$out/paraview-$tag.log" 2>&1 || { echo "compare-paraview: pvbatch failed, see $out/paraview-$tag.log" >&2; exit 1; }
  pv_ms=$("$python" -c "import json,sys; print('%.2f' % json.load(open(sys.argv[1]))['median_ms'])" "$out/paraview-$tag.json")

  rm -rf "$out/aura-$tag"
  # The size and the timeout for every process: the master's --size alone leaves the slaves and the
  # display at their config's size.
  aura_cmd=("$build/apps/aura-launch" -n "$k" --display --out "$out/aura-$tag" --config config/sortlast.cfg
            --set "Display.width=$size" --set "Display.height=$size" --set Server.timeoutMs=60000
            --set "Renderer.shading=$shading" --
            "$build/apps/aura-volume" --volume data/ct-head.mhd --tf ct-bone --frames "$total" --size "${size}x${size}")
  echo "compare-paraview: K=$k, shading $shading: Aura"
  "${aura_cmd[@]}" >"$out/aura-$tag.log" 2>&1 || { echo "compare-paraview: aura-launch failed, see $out/aura-$tag.log" >&2; exit 1; }
  # The display server writes frame n when it is complete: the time from the
  # last warm-up frame to the last frame, per frame, is the steady-state period.
  aura_ms=$("$python" - "$out/aura-$tag" "$warmup" "$total" <<'EOF'
import os, sys
d, w, t = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
stamp = lambda n: os.stat(os.path.join(d, 'frame_%04d.png' % n)).st_mtime_ns
print('%.2f' % ((stamp(t - 1) - stamp(w - 1)) / 1e6 / (t - w)))
EOF
  )
  master_ms=$(sed -n 's/.*aura-volume: [0-9]* frames, median \([0-9.]*\) ms per frame.*/\1/p' "$out/aura-$tag.log" | tail -1)
  "$python" - "$k" "$shading" "$pv_ms" "$aura_ms" "${master_ms:-}" >>"$csv" <<'EOF'
import sys
k, shading, pv, aura, master = sys.argv[1], sys.argv[2], float(sys.argv[3]), float(sys.argv[4]), sys.argv[5]
print('%s,%s,%.2f,%.3f,%.2f,%.3f,%s,%.2f' % (k, shading, pv, 1000 / pv, aura, 1000 / aura, master, pv / aura))
EOF
  "$python" bench/paraview/side_by_side.py "$out/aura-$tag/frame_0000.png" "$out/paraview-$tag.png" \
    "$out/side-by-side-$tag.png" "Aura, K=$k, shading $shading" "ParaView, K=$k, shading $shading"
  commands+=("$(printf '%q ' "${pv_cmd[@]}")" "$(printf '%q ' "${aura_cmd[@]}")")
done
done

renderer=$("$python" -c "import json,sys; print(json.load(open(sys.argv[1]))['renderer'])" "$out/paraview-${ranks##* }-shading${shadings##* }.json")
cpu=$(sed -n 's/^model name\s*: //p' /proc/cpuinfo | head -1)
{
  echo "| K | shading | ParaView ms/frame | ParaView fps | Aura ms/frame | Aura fps | Aura/ParaView (fps) |"
  echo "|---|---|---|---|---|---|---|"
  tail -n +2 "$csv" | while IFS=, read -r k sh pms pfps ams afps _ ratio; do
    echo "| $k | $sh | $pms | $pfps | $ams | $afps | $ratio |"
  done
  echo
  echo "Machine: $cpu, $cores cores; load before the run: $load_before."
  echo "Renderer: ParaView: $renderer (GLX on Xvfb); Aura: the slaves' default <Renderer context=\"osmesa\"> (Mesa llvmpipe)."
  echo "Image ${size}x${size}; $warmup warm-up frames, then $frames timed frames of the orbit (2 pi n / $total)."
  echo
  echo "Commands:"
  echo
  for c in "${commands[@]}"; do echo "    $c"; done
} >"$out/compare.md"
cat "$out/compare.md"
