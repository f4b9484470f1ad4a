#!/usr/bin/env bash
# Image quality against a converged reference (issue 11, item 4): on the CT
# head (tf ct-bone) and the MRI head (tf mri-brain), each Renderer method at
# its default sampling against ray casting at sampling 8, at 512x512 in
# rgba32f over the default opaque black background. For each render: the
# median frame time aura-volume prints, PSNR (ImageMagick's compare) and
# SSIM (compare's, where this ImageMagick has it; else numpy: 11x11
# Gaussian window, sigma 1.5, K1 0.01, K2 0.03, mean of R, G and B), and a
# side-by-side PNG: render | reference | |difference| x 8. ParaView's image
# of the CT head too where pvpython exists, unshaded, against the unshaded
# reference (the two lighting models differ). Writes OUT/summary.md.
# Benchmark-only, never run in CI.
#
#   bench/quality.sh [--size 512] [--frames 3] [--build build] [--out out/quality]
#
# Every render is --frames F of one fixed view (the orbit's frame 0:
# azimuth 0, elevation 15 degrees, distance 3.6): frame 0 is compared, and
# with F >= 3 the median leaves out frame 0's texture upload.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"
source bench/lib.sh

size=512
frames=3
build=build
out=out/quality
while (($#)); do
  case "$1" in
    --size) size=$2; shift 2 ;;
    --frames) frames=$2; shift 2 ;;
    --build) build=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    -h|--help) sed -n '2,18p' "$0"; exit 0 ;;
    *) echo "quality: unknown option $1 (see --help)" >&2; exit 2 ;;
  esac
done

# Setup check: what this script needs beyond scripts/setup.sh.
volume_bin=$build/apps/aura-volume
[ -x "$volume_bin" ] || { echo "quality: $volume_bin missing: build Aura first (scripts/build.sh)" >&2; exit 1; }
for tool in compare convert; do
  command -v "$tool" >/dev/null || { echo "quality: $tool missing: ImageMagick (scripts/setup.sh installs it)" >&2; exit 1; }
done
if [ ! -f data/ct-head.mhd ] || [ ! -f data/mri-head.nii.gz ]; then bash scripts/setup.sh; fi
python=/usr/bin/python3  # Debian's, where apt puts numpy (a python3 first in PATH may lack it)
if compare -list metric | grep -qx SSIM; then
  ssim_tool=imagemagick
else
  ssim_tool=numpy
  if ! "$python" -c 'import numpy' 2>/dev/null; then
    echo "quality: this ImageMagick has no SSIM metric; installing python3-numpy for it"
    if [ "$(id -u)" -eq 0 ]; then apt-get install -y -q python3-numpy >/dev/null; else sudo apt-get install -y -q python3-numpy >/dev/null; fi
  fi
fi
mkdir -p "$out"

eye=(0 -3.4773 0.9317)  # distance 3.6 at elevation 15 degrees, azimuth 0

# render NAME VOLUME TF METHOD SAMPLING SHADING: OUT/NAME/frame_0000.png, and its median ms on stdout.
render() {
  local name=$1 vol=$2 tf=$3 method=$4 sampling=$5 shading=$6
  local dir=$out/$name
  rm -rf "$dir"
  mkdir -p "$dir"
  local cmd=("$volume_bin" --volume "$vol" --tf "$tf" --frames "$frames" --size "${size}x${size}" --eye "${eye[@]}"
    --set Renderer.framebuffer=rgba32f --set Renderer.method="$method" --set Renderer.sampling="$sampling" --set Renderer.shading="$shading" --out "$dir")
  echo "${cmd[*]}" >"$dir/command.txt"
  "${cmd[@]}" >"$dir/log.txt" 2>&1 || { echo "quality: $name failed:" >&2; cat "$dir/log.txt" >&2; exit 1; }
  sed -n 's/.*median \([0-9.]*\) ms per frame.*/\1/p' "$dir/log.txt" | tail -1
}

psnr() {  # compare prints the metric on stderr and exits 1 when the images differ
  compare -metric PSNR "$1" "$2" null: 2>&1 >/dev/null | awk '{print $1}' || true
}

ssim() {
  if [ "$ssim_tool" = imagemagick ]; then
    compare -metric SSIM "$1" "$2" null: 2>&1 >/dev/null | awk '{print $1}' || true
    return
  fi
  local a b
  a=$(mktemp) b=$(mktemp)
  convert "$1" -background black -alpha remove -depth 16 -endian LSB rgb:"$a"
  convert "$2" -background black -alpha remove -depth 16 -endian LSB rgb:"$b"
  "$python" - "$a" "$b" "$size" <<'EOF'
import sys
import numpy as np

def load(path, n):
    return np.fromfile(path, dtype='<u2').reshape(n, n, 3).astype(np.float64) / 65535.0

def blur(x, kernel):
    x = np.apply_along_axis(lambda r: np.convolve(r, kernel, mode='valid'), 0, x)
    return np.apply_along_axis(lambda r: np.convolve(r, kernel, mode='valid'), 1, x)

n = int(sys.argv[3])
a, b = load(sys.argv[1], n), load(sys.argv[2], n)
k = np.exp(-0.5 * (np.arange(11) - 5.0) ** 2 / 1.5 ** 2)
k /= k.sum()
c1, c2 = 0.01 ** 2, 0.03 ** 2
scores = []
for ch in range(3):
    x, y = a[:, :, ch], b[:, :, ch]
    mx, my = blur(x, k), blur(y, k)
    sxx, syy, sxy = blur(x * x, k) - mx * mx, blur(y * y, k) - my * my, blur(x * y, k) - mx * my
    s = ((2 * mx * my + c1) * (2 * sxy + c2)) / ((mx * mx + my * my + c1) * (sxx + syy + c2))
    scores.append(s.mean())
print(f"{np.mean(scores):.5f}")
EOF
  rm -f "$a" "$b"
}

side_by_side() {  # render | reference | |render - reference| x 8
  convert "$1" "$2" \( "$1" "$2" -compose difference -composite -evaluate multiply 8 \) -background black \
    -alpha remove +append "$3"
}

summary=$out/summary.md
{
  echo "# Quality against the converged reference ($size x $size, rgba32f over black)"
  echo
  echo "Reference: raycast at sampling 8. Machine: $(nproc) cores, $(uname -n); times: median of $frames frames"
  echo "of one view (frame 0, the compared one, uploads the volume). SSIM: $ssim_tool."
  echo
  echo "| volume | renderer | sampling | median ms | PSNR dB | SSIM | side by side |"
  echo "|---|---|---|---|---|---|---|"
} >"$summary"

# ct-unshaded is what ParaView's image is compared with: its lighting differs.
scenes=("ct data/ct-head.mhd ct-bone on" "mri data/mri-head.nii.gz mri-brain on" "ct-unshaded data/ct-head.mhd ct-bone off")
for scene in "${scenes[@]}"; do
  read -r tag vol tf shading <<<"$scene"
  echo "quality: $tag: reference (raycast, sampling 8)"
  ref_ms=$(render "$tag-reference" "$vol" "$tf" raycast 8 "$shading")
  ref=$out/$tag-reference/frame_0000.png
  echo "| $tag | raycast (reference) | 8 | $ref_ms | | | |" >>"$summary"
  for method in raycast slicing; do
    echo "quality: $tag: $method at sampling 1"
    ms=$(render "$tag-$method" "$vol" "$tf" "$method" 1 "$shading")
    img=$out/$tag-$method/frame_0000.png
    side_by_side "$img" "$ref" "$out/$tag-$method-side-by-side.png"
    echo "| $tag | $method | 1 | $ms | $(psnr "$img" "$ref") | $(ssim "$img" "$ref") | $tag-$method-side-by-side.png |" >>"$summary"
  done
done

note() {  # on the terminal and below the table
  echo "quality: $1"
  printf '\n%s\n' "$1" >>"$summary"
}

# ParaView's CT image, unshaded (bench/paraview/ct_orbit.py's frame 0: the
# same view), against Aura's unshaded reference.
if command -v pvpython >/dev/null && command -v Xvfb >/dev/null; then
  echo "quality: ct: ParaView"
  start_xvfb quality "$size" "$out"
  pv=$out/ct-paraview.png
  if DISPLAY="$xvfb_display" pvpython --force-offscreen-rendering bench/paraview/ct_orbit.py --volume data/ct-head.mhd --tf ct-bone \
    --frames 1 --warmup 0 --size "${size}x${size}" --png "$pv" --json "$out/ct-paraview.json" >"$out/ct-paraview.log" 2>&1; then
    ref=$out/ct-unshaded-reference/frame_0000.png
    side_by_side "$pv" "$ref" "$out/ct-paraview-side-by-side.png"
    echo "| ct-unshaded | ParaView | default | | $(psnr "$pv" "$ref") | $(ssim "$pv" "$ref") | ct-paraview-side-by-side.png |" >>"$summary"
  else
    note "ParaView failed, see $out/ct-paraview.log"
  fi
else
  note "ParaView skipped: no pvpython or Xvfb (bench/setup-paraview.sh installs them; never in CI)"
fi
echo "quality: wrote $summary"
cat "$summary"
