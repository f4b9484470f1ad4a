#!/usr/bin/env bash
# The cost of <Server tls="on"> on a frame (issue #12): the CT head at
# 512x512 through aura-launch -n 2 --display, tls off and on back to back,
# ROUNDS times alternating. Per run: the master's median frame_ms and the
# display's median frame_ms over the measured frames (performance logs;
# the first WARMUP frames left out), the Aura bytes the display received
# per frame (TLS records add about 22 bytes per 16 KiB on top), and the
# CPU seconds of every process of the session (user + system, from
# getrusage of aura-launch's waited-for children: the work itself,
# whatever else runs on the machine).
#   bash bench/tls.sh [--frames N] [--rounds R] [--out DIR]
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
source "$root/bench/lib.sh"
build="${AURA_BUILD_DIR:-$root/build}"
frames=20 warmup=4 rounds=2 out="$root/out/tls"
while [ $# -gt 0 ]; do
  case "$1" in
    --frames) frames=$2; shift 2 ;;
    --rounds) rounds=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    *) echo "tls.sh: unknown argument '$1' (expected --frames N, --rounds R, --out DIR)" >&2; exit 2 ;;
  esac
done
[ "$frames" -gt "$warmup" ] || { echo "tls.sh: --frames must exceed the $warmup warm-up frames" >&2; exit 2; }
require_binaries tls "$build" aura-launch aura-ars aura-slave aura-display aura-volume
mkdir -p "$out"
bash "$root/scripts/make-test-certificates.sh" "$out/certificates" >/dev/null
c="$out/certificates"
for r in $(seq 1 "$rounds"); do
  for tls in off on; do
    dir="$out/round$r-$tls"
    rm -rf "$dir" && mkdir -p "$dir"
    python3 - "$dir" "$build/apps/aura-launch" -n 2 --display --out "$dir/frames" \
        --set Display.width=512 --set Display.height=512 --set Server.timeoutMs=120000 \
        --set Performance.enabled=on --set "Performance.output=$dir/perf-%s.csv" \
        --set "Server.tls=$tls" --set "Server.certificate=$c/node.pem" --set "Server.key=$c/node-key.pem" \
        --set "Server.ca=$c/ca.pem" \
        -- aura-volume --volume "$root/data/ct-head.mhd" --tf ct-bone --frames "$frames" <<'PY'
import resource, subprocess, sys
dir, argv = sys.argv[1], sys.argv[2:]
with open(f"{dir}/log", "w") as log:
    status = subprocess.call(argv, stdout=log, stderr=subprocess.STDOUT)
usage = resource.getrusage(resource.RUSAGE_CHILDREN)
with open(f"{dir}/cpu.txt", "w") as f:
    f.write(f"{usage.ru_utime + usage.ru_stime}\n")
sys.exit(status)
PY
  done
done
python3 - "$out" "$warmup" "$rounds" <<'PY'
import csv, statistics, sys
out, warmup, rounds = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
def rows(path):
    with open(path, newline="") as f:
        return [r for r in csv.DictReader(f) if float(r["frames"]) == 1 and float(r["frame"]) >= warmup]
print("| round | tls | master frame ms (median) | display frame ms (median) | display MB received / frame | session CPU s |")
print("|---|---|---|---|---|---|")
for r in range(1, rounds + 1):
    for tls in ("off", "on"):
        d = f"{out}/round{r}-{tls}"
        master, display = rows(f"{d}/perf-master.csv"), rows(f"{d}/perf-display.csv")
        ms = statistics.median(float(x["frame_ms"]) for x in master)
        dms = statistics.median(float(x["frame_ms"]) for x in display)
        mb = statistics.median(float(x["bytes_received"]) for x in display) / 1e6
        cpu = float(open(f"{d}/cpu.txt").read())
        print(f"| {r} | {tls} | {ms:.1f} | {dms:.1f} | {mb:.3f} | {cpu:.1f} |")
PY
