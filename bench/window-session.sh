#!/usr/bin/env bash
# The display's window (docs/interactive.md) under Xvfb: for each slave count
# a session at SIZE^2 with `aura-launch --display --window`, DRAGS drags by
# xdotool across the window, then the window's own fps (its title, sampled
# SAMPLES times a second apart), the display's median frame time and the
# input-to-display latency over the drags' events; "present" is the
# display's present_ms (the window's upload, blit and swap, and the ack; no
# PNGs are written); "median / frame" the latency in display frame times
# (the issue's target: at most 1.5), both of the session's frames and of the
# frames that applied the drags' input. Each drag is one xdotool process
# (its 20 motions chained), so that the injector takes little of the CPU
# the session renders with.
# Usage: bench/window-session.sh [BUILD_DIR] (env: SIZE=512 COUNTS="2 4" MODE=binaryswap DRAGS=4 SAMPLES=5
#        IN_FLIGHT=1 VOLUME=: a small synthetic volume, or a file such as data/ct-head.mhd)
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=$(cd "${1:-$root/build}" && pwd)
size=${SIZE:-512}
work=$(mktemp -d)
xvfb_pid=""
launch_pid=""
cleanup() {
  if [ -n "$launch_pid" ]; then kill "$launch_pid" 2>/dev/null || true; fi
  if [ -n "$xvfb_pid" ]; then kill "$xvfb_pid" 2>/dev/null || true; fi
  rm -rf "$work"
}
trap cleanup EXIT
Xvfb -displayfd 3 -screen 0 1280x1024x24 -noreset -nolisten tcp 3>"$work/display" 2>"$work/xvfb.log" &
xvfb_pid=$!
for _ in $(seq 100); do [ -s "$work/display" ] && break; sleep 0.1; done
DISPLAY=":$(head -1 "$work/display")"
export DISPLAY
[ "$DISPLAY" != ":" ] || { echo "Xvfb did not start: $(cat "$work/xvfb.log")" >&2; exit 1; }

volume=${VOLUME:-}
if [ -z "$volume" ]; then  # the tests' 24x20x16 volume
  python3 -c "import sys; sys.stdout.buffer.write(bytes((x*7+y*5+z*11)%256 for z in range(16) for y in range(20) for x in range(24)))" >"$work/vol.raw"
  printf 'ObjectType = Image\nNDims = 3\nDimSize = 24 20 16\nElementType = MET_UCHAR\nElementSpacing = 1 1 1.5\nElementDataFile = vol.raw\n' >"$work/vol.mhd"
  volume=$work/vol.mhd
fi
# The median of column $2 of the CSV $1.
median() {
  awk -F, -v name="$2" 'NR==1 { for (i = 1; i <= NF; ++i) if ($i == name) c = i; next } c { print $c }' "$1" |
    sort -g | awk '{ v[NR] = $1 } END { if (NR) print v[int((NR + 1) / 2)] }'
}
# Events, median, p95 and the input frames' median of the display's latency line in the log $1.
latency_of() {
  sed -n 's/.*latency over \([0-9]*\) events: median \([0-9.]*\) ms, p95 \([0-9.]*\) ms; the [0-9]* frames that applied them: median \([0-9.]*\) ms.*/\1 \2 \3 \4/p' "$1" |
    grep . || echo "0 0 0 0"
}
ratio() { awk -v m="$1" -v f="$2" 'BEGIN { printf "%.2f", (f > 0 ? m / f : 0) }'; }
echo "| n | size | events | latency median ms | p95 ms | window fps (title, median of ${SAMPLES:-5}) | display frame ms | present ms | input frame ms | median / frame | median / input frame |"
echo "|---|------|--------|-------------------|--------|-----------------------------|------------------|------------|----------------|----------------|----------------------|"
for n in ${COUNTS:-2 4}; do
  run=$work/n$n
  mkdir -p "$run"
  cat >"$run/aura.cfg" <<EOF
<Aura>
  <Display width="$size" height="$size" title="AuraBench"/>
  <Server timeoutMs="20000" framesInFlight="${IN_FLIGHT:-1}"/>
  <SortLast mode="${MODE:-binaryswap}"/>
  <Performance enabled="on" output="$run/perf-%s.csv"/>
  <Viewport type="remote"><Processor name="transmit"/></Viewport>
  <Viewport type="slave"><Processor name="receive"/><Processor name="forward"/><Processor name="sort_last"/><Processor name="opengl"/><Processor name="send_buffer"/></Viewport>
</Aura>
EOF
  "$build/apps/aura-launch" -n "$n" --display --window --config "$run/aura.cfg" -- aura-volume --volume "$volume" \
    --tf "$([ -n "${VOLUME:-}" ] && echo ct-bone || echo grayscale)" --frames 1000000 --quiet >"$run/launch.log" 2>&1 &
  launch_pid=$!
  window=$(timeout 60 xdotool search --sync --name '^AuraBench: frame' | head -1)
  c=$((size / 2)) step=$((size / 40))  # each drag: half the width in 20 motions
  for d in $(seq "${DRAGS:-4}"); do
    drag=(mousemove --window "$window" $((c / 2)) "$c" mousedown 1)
    for s in $(seq 20); do
      drag+=(mousemove --window "$window" $((c / 2 + step * s)) $((c + (d % 2 ? s : -s))) sleep 0.05)
    done
    xdotool "${drag[@]}" mouseup 1
  done
  fps=$(for _ in $(seq "${SAMPLES:-5}"); do sleep 1; xdotool getwindowname "$window" | sed -n 's/.*, \([0-9.]*\) fps$/\1/p'; done |
        sort -g | awk '{ v[NR] = $1 } END { if (NR) print v[int((NR + 1) / 2)] }')
  kill -TERM "$launch_pid"
  wait "$launch_pid" || true
  launch_pid=""
  read -r events median p95 input < <(latency_of "$run/launch.log")
  frame=$(median "$run/perf-display.csv" frame_ms)
  present=$(median "$run/perf-display.csv" present_ms)
  printf '| %s | %s² | %s | %.1f | %.1f | %s | %.1f | %.2f | %.1f | %s | %s |\n' "$n" "$size" "$events" "$median" "$p95" \
    "${fps:-?}" "${frame:-0}" "${present:-0}" "$input" "$(ratio "$median" "${frame:-0}")" "$(ratio "$median" "$input")"
done
