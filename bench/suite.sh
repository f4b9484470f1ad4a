#!/usr/bin/env bash
# The benchmark suite (thesis chapter 5, figures 5.1-5.4): installs what is
# missing (scripts/setup.sh, bench/setup-bench.sh), builds the five programs
# a sort-last run needs and runs bench/suite.py, which writes tables and
# plots into out/bench/ (summary.md collects them). Arguments go to
# suite.py: --quick for a short test, --frames N, --out DIR; --help.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build="${AURA_BUILD_DIR:-$root/build}"
bash "$root/scripts/setup.sh"
bash "$root/bench/setup-bench.sh" || true  # without gnuplot: tables, no plots (suite.py says so)
command -v python3 >/dev/null || { echo "suite: python3 not found (apt-get install python3)" >&2; exit 1; }
[ -f "$build/CMakeCache.txt" ] || cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DAURA_WERROR=ON >/dev/null
cmake --build "$build" -j"$(nproc)" --target aura-launch aura-ars aura-slave aura-display aura-volume >/dev/null
exec python3 "$root/bench/suite.py" --build "$build" --command "bash bench/suite.sh${*:+ $*}" "$@"
