#!/usr/bin/env bash
# Load balance of the sort-last bricks (issue #15): for the CT head and the
# MRI at 512x512 on n = 2, 4, 8 slaves, once with <SortLast balance="off">
# (even voxel counts) and once with "voxels" (equal visible voxels), the
# slaves' render time (opengl_ms of the performance log, which ends with a
# glFinish while the log is on: docs/performance.md) and its imbalance:
#   max/mean  per frame, the slowest slave's opengl_ms over the slaves' mean,
#             averaged over the measured frames (the frame waits for the slowest)
#   of means  the largest per-slave mean over the mean of the per-slave means
# Frames orbit the volume (aura-volume's default camera); the first WARMUP
# frames (volume transfer, cropping, upload) are left out.
#   bash bench/balance.sh [--frames N] [--ranks "2 4 8"] [--volumes "ct mri"] [--out DIR]
# Every slave renders at once: on a machine with fewer cores than slaves the
# times include waiting for a core, so measure it on a quiet machine.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build="${AURA_BUILD_DIR:-$root/build}"
frames=12 warmup=2 ranks="2 4 8" volumes="ct mri" out="$root/out/balance"
while [ $# -gt 0 ]; do
  case "$1" in
    --frames) frames=$2; shift 2 ;;
    --ranks) ranks=$2; shift 2 ;;
    --volumes) volumes=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    *) echo "balance.sh: unknown argument '$1' (expected --frames N, --ranks LIST, --volumes LIST, --out DIR)" >&2; exit 2 ;;
  esac
done
[ "$frames" -gt "$warmup" ] || { echo "balance.sh: --frames must exceed the $warmup warm-up frames" >&2; exit 2; }
for p in aura-launch aura-ars aura-slave aura-display aura-volume; do
  [ -x "$build/apps/$p" ] || { echo "balance.sh: $build/apps/$p not built (cmake --build build)" >&2; exit 1; }
done
volumeOf() { case "$1" in ct) echo "data/ct-head.mhd ct-bone" ;; mri) echo "data/mri-head.nii.gz mri-brain" ;;
  *) echo "balance.sh: unknown volume '$1' (expected ct or mri)" >&2; exit 2 ;; esac; }
mkdir -p "$out"
for v in $volumes; do
  read -r file tf <<<"$(volumeOf "$v")"
  for n in $ranks; do
    for balance in off voxels; do
      dir="$out/$v-n$n-$balance"
      rm -rf "$dir" && mkdir -p "$dir"
      if ! "$build/apps/aura-launch" -n "$n" --display --out "$dir/frames" \
          --set "SortLast.balance=$balance" --set Display.width=512 --set Display.height=512 \
          --set Server.timeoutMs=120000 --set Performance.enabled=on --set "Performance.output=$dir/perf-%s.csv" \
          -- aura-volume --volume "$root/$file" --tf "$tf" --frames "$frames" >"$dir/log" 2>&1; then
        echo "balance.sh: $v n=$n balance=$balance failed; see $dir/log" >&2
        exit 1
      fi
    done
  done
done
python3 - "$out" "$warmup" "$volumes" "$ranks" <<'PY'
import csv, os, sys
out, warmup, volumes, ranks = sys.argv[1], int(sys.argv[2]), sys.argv[3].split(), sys.argv[4].split()

def slave_times(dir, n):
    """Per slave, opengl_ms of each measured frame."""
    times = []
    for r in range(n):
        with open(os.path.join(dir, f"perf-slave{r}.csv"), newline="") as f:
            rows = [row for row in csv.DictReader(f) if float(row["frames"]) == 1 and float(row["frame"]) >= warmup]
        times.append({int(float(row["frame"])): float(row["opengl_ms"]) for row in rows})
    frames = sorted(set.intersection(*(set(t) for t in times)))
    if not frames:
        sys.exit(f"balance.sh: no measured frame common to every slave in {dir}")
    return [[t[f] for t in times] for f in frames]

print(f"| volume | n | balance | slave opengl ms (mean) | max/mean per frame | of means |")
print(f"|---|---|---|---|---|---|")
for v in volumes:
    for n in ranks:
        for balance in ("off", "voxels"):
            per_frame = slave_times(os.path.join(out, f"{v}-n{n}-{balance}"), int(n))
            ratio = sum(max(f) / (sum(f) / len(f)) for f in per_frame) / len(per_frame)
            means = [sum(f[r] for f in per_frame) / len(per_frame) for r in range(int(n))]
            mean = sum(means) / len(means)
            print(f"| {v} | {n} | {balance} | {mean:.1f} | {ratio:.3f} | {max(means) / mean:.3f} |")
PY
