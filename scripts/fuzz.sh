#!/usr/bin/env bash
# Builds the libFuzzer targets of tests/fuzz (clang-14, ASan + UBSan) in
# their own build folder and runs each over its seed corpus, then for
# SECONDS more (default 60). A finding stops the script with its input
# saved in the build folder (crash-*, leak-*, timeout-*).
#   scripts/fuzz.sh [SECONDS] [TARGET...]
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build="${AURA_FUZZ_BUILD_DIR:-$root/build-fuzz}"
seconds="${1:-60}"
shift || true
cmake -S "$root/tests/fuzz" -B "$build" -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_BUILD_TYPE=None >/dev/null
cmake --build "$build" -j"$(nproc)" >/dev/null
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
  targets=($(cd "$root/tests/fuzz/corpus" && ls))
fi
for t in "${targets[@]}"; do
  # New inputs go to a scratch corpus, so the checked-in seeds stay small.
  work="$build/corpus/$t"
  mkdir -p "$work"
  echo "fuzz: $t for ${seconds} s"
  (cd "$build" && "./$t" -max_total_time="$seconds" -print_final_stats=1 -timeout=10 -rss_limit_mb=2048 \
     "$work" "$root/tests/fuzz/corpus/$t" 2>"$build/$t.log") || {
    tail -40 "$build/$t.log"
    echo "fuzz: $t found a failure (log: $build/$t.log)" >&2
    exit 1
  }
  grep -E "stat::number_of_executed_units|cov:" "$build/$t.log" | tail -2
done
