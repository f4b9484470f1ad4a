#!/usr/bin/env bash
# Input-to-display latency of the browser viewer (docs/interactive.md): for
# each compositing mode and slave count, a session at SIZE^2 steered by
# headless chromium (tests/browser/viewer.test.mjs with DRAGS drags), and the
# display's median and p95 over the drags' events, in frame times both of
# the session's frames and of the frames that applied the drags' input.
# Usage: bench/interactive-latency.sh [BUILD_DIR] (env: SIZE=512 MODES="binaryswap directsend pipeline"
#        COUNTS="1 2 4" IN_FLIGHT="1 2" DRAGS=6 VOLUME=: the test's small volume, or a file such as
#        data/ct-head.mhd)
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=$(cd "${1:-$root/build}" && pwd)
size=${SIZE:-512}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
ratio() { awk -v m="$1" -v f="$2" 'BEGIN { printf "%.2f", (f > 0 ? m / f : 0) }'; }
echo "| mode | n | frames in flight | events | median ms | p95 ms | frame ms (display, median) | input frame ms | median / frame | median / input frame |"
echo "|------|---|------------------|--------|-----------|--------|----------------------------|----------------|----------------|----------------------|"
for mode in ${MODES:-binaryswap directsend pipeline}; do
  for n in ${COUNTS:-1 2 4}; do
   for f in ${IN_FLIGHT:-1 2}; do
    run="$work/$mode-$n-$f"
    out=$(AURA_VIEWER_SIZE=$size AURA_VIEWER_SLAVES=$n AURA_VIEWER_MODE=$mode AURA_VIEWER_DRAGS=${DRAGS:-6} \
          AURA_VIEWER_IN_FLIGHT=$f AURA_VIEWER_VOLUME=${VOLUME:-} \
          node "$root/tests/browser/viewer.test.mjs" "$build" "$run" 2>&1) ||
      { echo "| $mode | $n | $f | failed: $(grep -m1 'failed' <<<"$out") | | | | |"; continue; }
    read -r events median p95 input < <(sed -n 's/.*latency over \([0-9]*\) events: median \([0-9.]*\) ms, p95 \([0-9.]*\) ms; the [0-9]* frames that applied them: median \([0-9.]*\) ms.*/\1 \2 \3 \4/p' <<<"$out")
    # The display's frame time: column frame_ms of its performance log, median over the rows.
    frame=$(awk -F, 'NR==1 { for (i = 1; i <= NF; ++i) if ($i == "frame_ms") c = i; next } c { print $c }' \
              "$run/perf-display.csv" | sort -g | awk '{ v[NR] = $1 } END { if (NR) print v[int((NR + 1) / 2)] }')
    printf '| %s | %s | %s | %s | %.1f | %.1f | %.1f | %.1f | %s | %s |\n' "$mode" "$n" "$f" "$events" "$median" "$p95" \
      "${frame:-0}" "${input:-0}" "$(ratio "$median" "${frame:-0}")" "$(ratio "$median" "${input:-0}")"
   done
  done
done
