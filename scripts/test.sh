#!/usr/bin/env bash
# Sets up a fresh Debian 12 machine (packages, data/), builds Aura and runs
# the whole test suite through CTest, then the whole suite again under ASan
# and UBSan (scripts/sanitize.sh), then the fuzz targets: about 40 min on a
# clean 2-core clone (docs/testing.md).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build="${AURA_BUILD_DIR:-$root/build}"
bash "$root/scripts/setup.sh"
bash "$root/scripts/build.sh"
ctest --test-dir "$build" --output-on-failure -j"$(nproc)" --timeout 600
bash "$root/scripts/sanitize.sh"
# Every fuzz target over its seeds, then AURA_FUZZ_SECONDS (default 60) more
# each, two at a time on 2 cores; scripts/fuzz.sh runs longer.
bash "$root/scripts/fuzz.sh" "${AURA_FUZZ_SECONDS:-60}"
