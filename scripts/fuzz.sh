#!/usr/bin/env bash
# Builds the libFuzzer targets of tests/fuzz (clang-14, ASan + UBSan) in
# their own build folder and runs each over its seed corpus, then for
# SECONDS more (default 60), as many targets at once as there are cores. A
# finding fails the script with its input saved in the build folder
# (crash-*, leak-*, timeout-*).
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
# One libFuzzer process per target (each uses one core), AURA_FUZZ_JOBS
# (default: the cores) at a time; any finding fails the script once all ran.
fuzz_one() {
  local t=$1 work="$build/corpus/$1"
  # New inputs go to a scratch corpus, so the checked-in seeds stay small.
  mkdir -p "$work"
  echo "fuzz: $t for ${seconds} s"
  if (cd "$build" && "./$t" -max_total_time="$seconds" -print_final_stats=1 -timeout=10 -rss_limit_mb=2048 \
     "$work" "$root/tests/fuzz/corpus/$t" 2>"$build/$t.log"); then
    echo "fuzz: $t: $(grep -E "stat::number_of_executed_units" "$build/$t.log" | tail -1)"
  else
    tail -40 "$build/$t.log"
    echo "fuzz: $t found a failure (log: $build/$t.log)" >&2
    return 1
  fi
}
export -f fuzz_one
export root build seconds
printf '%s\n' "${targets[@]}" | xargs -P "${AURA_FUZZ_JOBS:-$(nproc)}" -I{} bash -c 'fuzz_one "$1"' _ {} || {
  echo "fuzz: a target failed (see above)" >&2
  exit 1
}
