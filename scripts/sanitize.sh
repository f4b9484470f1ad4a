#!/usr/bin/env bash
# Builds Aura with ASan and UBSan (-DAURA_SANITIZE=ON) in its own build
# folder and runs the whole test suite there (scripts/test.sh runs it in CI;
# extra arguments go to ctest, e.g. -R Codec). A report ends the process
# with a failing status (ASan and UBSan 1, LeakSanitizer 23), on stderr:
# log_path loses the report on this machine (GCC 12), so it is not used.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build="${AURA_SANITIZE_BUILD_DIR:-$root/build-asan}"
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
# -O1 -g1 (line tables: reports still name file and line): instrumented
# code at -O2 -g took 2.4x the plain build's compile time, at -O1 -g1 1.37x
# (docs/testing.md).
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" \
  -DAURA_WERROR=ON -DAURA_SANITIZE=ON -DAURA_BUILD_BENCH=OFF "${launcher[@]}" >/dev/null
# verify_asan_link_order=0: InstallTest builds programs out of tree against
# the installed (instrumented) libaura without -fsanitize, so the ASan
# runtime comes in through libaura rather than first; that is allowed.
export ASAN_OPTIONS="detect_leaks=1:verify_asan_link_order=0"
export LSAN_OPTIONS="suppressions=$root/tests/sanitize/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
# The build runs the tests too (gtest_discover_tests lists them), under the
# same options.
cmake --build "$build" -j"$(nproc)"
ctest --test-dir "$build" --output-on-failure -j"$(nproc)" --timeout 900 "$@"
