#!/usr/bin/env bash
# Load balance of the sort-last bricks (issue #15): for the CT head and the
# MRI at 512x512 on n = 2, 4, 8 slaves, once with <SortLast balance="off">
# (even voxel counts), "voxels" (equal visible voxels) and "blocks" (equal
# voxels in the blocks empty-space skipping samples), the
# slaves' render time (opengl_ms of the performance log, which ends with a
# glFinish while the log is on: docs/performance.md) and its imbalance:
#   max/mean  per frame, the slowest slave's opengl_ms over the slaves' mean,
#             averaged over the measured frames (the frame waits for the slowest)
#   of means  the largest per-slave mean over the mean of the per-slave means
#   cpu max/mean  the busiest slave's CPU time (all its threads, llvmpipe's
#             included, sampled from /proc until it exits) over the slaves'
#             mean: the work itself, whatever else runs on the machine
# Frames orbit the volume (aura-volume's default camera); the first WARMUP
# frames (volume transfer, cropping, upload) are left out of the times.
#   bash bench/balance.sh [--frames N] [--ranks "2 4 8"] [--volumes "ct mri"]
#                         [--modes "off voxels blocks"] [--out DIR]
# Every slave renders at once: on a machine with fewer cores than slaves the
# opengl times include waiting for a core (a slave that finishes early
# hands its core to the others, which hides imbalance); CPU time does not.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
source "$root/bench/lib.sh"
build="${AURA_BUILD_DIR:-$root/build}"
frames=12 warmup=2 ranks="2 4 8" volumes="ct mri" modes="off voxels blocks" out="$root/out/balance"
while [ $# -gt 0 ]; do
  case "$1" in
    --frames) frames=$2; shift 2 ;;
    --ranks) ranks=$2; shift 2 ;;
    --volumes) volumes=$2; shift 2 ;;
    --modes) modes=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    *) echo "balance.sh: unknown argument '$1' (expected --frames N, --ranks LIST, --volumes LIST, --modes LIST, --out DIR)" >&2; exit 2 ;;
  esac
done
[ "$frames" -gt "$warmup" ] || { echo "balance.sh: --frames must exceed the $warmup warm-up frames" >&2; exit 2; }
require_binaries balance "$build" aura-launch aura-ars aura-slave aura-display aura-volume
volumeOf() { case "$1" in ct) echo "data/ct-head.mhd ct-bone" ;; mri) echo "data/mri-head.nii.gz mri-brain" ;;
  *) echo "balance.sh: unknown volume '$1' (expected ct or mri)" >&2; exit 2 ;; esac; }
mkdir -p "$out"
for v in $volumes; do
  read -r file tf <<<"$(volumeOf "$v")"
  for n in $ranks; do
    for balance in $modes; do
      dir="$out/$v-n$n-$balance"
      rm -rf "$dir" && mkdir -p "$dir"
      python3 - "$dir" <<'PY' &
import os, sys, time
# Every 0.2 s until stopped: the CPU seconds of each aura-slave writing this
# run's performance log (its rank from the log's name), the last one seen.
dir, tick, cpu = sys.argv[1], os.sysconf("SC_CLK_TCK"), {}
while not os.path.exists(os.path.join(dir, "stop")):
    for pid in filter(str.isdigit, os.listdir("/proc")):
        try:
            fds = [os.readlink(f"/proc/{pid}/fd/{fd}") for fd in os.listdir(f"/proc/{pid}/fd")]
            logs = [f for f in fds if f.startswith(os.path.join(dir, "perf-slave"))]
            if logs:
                with open(f"/proc/{pid}/stat") as f:
                    fields = f.read().rsplit(")", 1)[1].split()
                rank = int(os.path.basename(logs[0])[len("perf-slave"):-len(".csv")])
                cpu[rank] = (int(fields[11]) + int(fields[12])) / tick
        except (OSError, ValueError):
            pass
    time.sleep(0.2)
with open(os.path.join(dir, "cpu.txt"), "w") as f:
    f.writelines(f"{r} {s}\n" for r, s in sorted(cpu.items()))
PY
      sampler=$!
      if ! "$build/apps/aura-launch" -n "$n" --display --out "$dir/frames" \
          --set "SortLast.balance=$balance" --set Display.width=512 --set Display.height=512 \
          --set Server.timeoutMs=120000 --set Performance.enabled=on --set "Performance.output=$dir/perf-%s.csv" \
          -- aura-volume --volume "$root/$file" --tf "$tf" --frames "$frames" >"$dir/log" 2>&1; then
        echo "balance.sh: $v n=$n balance=$balance failed; see $dir/log" >&2
        touch "$dir/stop"; wait "$sampler"
        exit 1
      fi
      touch "$dir/stop"; wait "$sampler"
    done
  done
done
python3 - "$out" "$warmup" "$volumes" "$ranks" "$modes" <<'PY'
import csv, os, sys
out, warmup = sys.argv[1], int(sys.argv[2])
volumes, ranks, modes = sys.argv[3].split(), sys.argv[4].split(), sys.argv[5].split()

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

def cpu_ratio(dir, n):
    with open(os.path.join(dir, "cpu.txt")) as f:
        cpu = dict(line.split() for line in f)
    if len(cpu) != n:
        sys.exit(f"balance.sh: CPU times of {len(cpu)} of {n} slaves in {dir}")
    seconds = [float(s) for s in cpu.values()]
    return sum(seconds) / n, max(seconds) / (sum(seconds) / n)

print("| volume | n | balance | slave opengl ms (mean) | max/mean per frame | of means | slave CPU s (mean) | cpu max/mean |")
print("|---|---|---|---|---|---|---|---|")
for v in volumes:
    for n in ranks:
        for balance in modes:
            dir = os.path.join(out, f"{v}-n{n}-{balance}")
            per_frame = slave_times(dir, int(n))
            cpu_mean, cpu_max = cpu_ratio(dir, int(n))
            ratio = sum(max(f) / (sum(f) / len(f)) for f in per_frame) / len(per_frame)
            means = [sum(f[r] for f in per_frame) / len(per_frame) for r in range(int(n))]
            mean = sum(means) / len(means)
            print(f"| {v} | {n} | {balance} | {mean:.1f} | {ratio:.3f} | {max(means) / mean:.3f} | {cpu_mean:.1f} | {cpu_max:.3f} |")
PY
