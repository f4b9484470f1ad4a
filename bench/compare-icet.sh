#!/usr/bin/env bash
# IceT against Aura's compositing strategies on the CT head's real partial
# images: for every rank count n and image size, aura-launch renders one
# orbit frame with n sort-last slaves (config/sortlast.cfg) and dumps each
# slave's brick image and the visibility order; then aura-bench-icet
# composites them under mpirun, IceT over MPI's shared memory (vader) and
# over TCP, Aura over its loopback TcpCommunicator and over MPI
# (MpiCommunicator, the same MPI transport as IceT's). Writes OUT/icet.csv and
# OUT/icet.md. Benchmark-only: without mpirun or aura-bench-icet (built when
# IceT and MPI are installed, bench/setup-paraview.sh) it says so and exits 0.
#
# Aura runs with each SortLast sparse form of --sparse (IceT always
# composites its sparse images: rle is the like for like).
#
#   bench/compare-icet.sh [--ranks "2 4 8"] [--sizes "512 1024"] [--sparse "off rle"] [--frames 25]
#                         [--warmup 3] [--build build] [--out BUILD/bench/compare-icet]
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"
source bench/lib.sh

ranks="2 4 8"
sizes="512 1024"
sparse="off rle"
frames=25
warmup=3
build=build
out=""
while (($#)); do
  case "$1" in
    --ranks) ranks=$2; shift 2 ;;
    --sizes) sizes=$2; shift 2 ;;
    --sparse) sparse=$2; shift 2 ;;
    --frames) frames=$2; shift 2 ;;
    --warmup) warmup=$2; shift 2 ;;
    --build) build=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    -h|--help) sed -n '2,16p' "$0"; exit 0 ;;
    *) echo "compare-icet: unknown option $1 (see --help)" >&2; exit 2 ;;
  esac
done
out=${out:-$build/bench/compare-icet}

command -v mpirun >/dev/null || { echo "compare-icet: skipped: mpirun is not installed (bench/setup-paraview.sh)"; exit 0; }
[ -x "$build/bench/aura-bench-icet" ] || {
  echo "compare-icet: skipped: $build/bench/aura-bench-icet not built (needs IceT and MPI: bench/setup-paraview.sh, then re-run cmake)"
  exit 0
}
require_binaries compare-icet "$build" aura-launch aura-volume aura-slave aura-ars aura-display
[ -f data/ct-head.mhd ] || bash scripts/setup.sh
mkdir -p "$out"
csv="$out/icet.csv"
rm -f "$csv"
load_before=$(uptime | sed 's/.*load average: //')

# pml ob1 makes the btl choice count (UCX would bypass it). Open MPI's own
# policy for waiting is kept: it polls, and yields the core when there are
# more ranks than cores.
mpi=(mpirun --oversubscribe --mca pml ob1)
[ "$(id -u)" -ne 0 ] || mpi+=(--allow-run-as-root)
commands=()
for size in $sizes; do
  for n in $ranks; do
    images="$out/images-$n-$size"
    rm -rf "$images"
    # The image size and the timeout for every process (the master's --size alone leaves the slaves at
    # their config's size); eight slaves on two cores can take a while over the first frame.
    dump=("$build/apps/aura-launch" -n "$n" --display --out "$images/final" --dump "$images" --config config/sortlast.cfg
          --set "Display.width=$size" --set "Display.height=$size" --set Server.timeoutMs=60000 --
          "$build/apps/aura-volume" --volume data/ct-head.mhd --tf ct-bone --frames 1 --size "${size}x${size}")
    echo "compare-icet: n=$n ${size}x${size}: rendering the partial images"
    "${dump[@]}" >"$out/render-$n-$size.log" 2>&1 || {
      echo "compare-icet: aura-launch failed, see $out/render-$n-$size.log" >&2
      exit 1
    }
    for transport in vader tcp; do
      btl=(--mca btl "$transport,self")
      [ "$transport" = vader ] || btl+=(--mca btl_tcp_if_include lo)
      extra=(--aura tcp mpi)
      [ "$transport" = vader ] || extra=(--aura mpi)  # Aura's own TCP is the same either way: timed once
      bench=("${mpi[@]}" "${btl[@]}" -np "$n" "$build/bench/aura-bench-icet" --images "$images" --frames "$frames"
             --warmup "$warmup" --csv "$csv" --transport "$transport" --out "$out/final-$n-$size-$transport" "${extra[@]}"
             --sparse $sparse)
      echo "compare-icet: n=$n ${size}x${size}: compositing, MPI over $transport"
      "${bench[@]}" >"$out/bench-$n-$size-$transport.log" 2>&1 || {
        echo "compare-icet: aura-bench-icet failed, see $out/bench-$n-$size-$transport.log" >&2
        exit 1
      }
    done
    commands+=("$(printf '%q ' "${dump[@]}")" "$(printf '%q ' "${bench[@]}")")
  done
done

cpu=$(sed -n 's/^model name\s*: //p' /proc/cpuinfo | head -1)
{
  python3 bench/icet/report.py "$csv"
  echo "Machine: $cpu, $(nproc) cores; load before the run: $load_before. $frames timed frames after $warmup warm-up"
  echo "frames; a frame's time is the slowest rank's. Max diff: the largest channel difference of the final image"
  echo "from the sequential back-to-front composite of the inputs."
  echo
  echo "Commands (the last of each pair is the TCP run; the vader run differs in --mca btl vader,self and"
  echo "times Aura's own TCP too: --aura tcp mpi):"
  echo
  for c in "${commands[@]}"; do echo "    $c"; done
} >"$out/icet.md"
cat "$out/icet.md"
