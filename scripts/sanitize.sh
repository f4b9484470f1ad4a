#!/usr/bin/env bash
# Builds Aura with ASan and UBSan (-DAURA_SANITIZE=ON, clang-14) in its own
# build folder and runs the whole test suite there (scripts/test.sh runs it
# in CI; extra arguments go to ctest, e.g. -R Codec). A report ends the
# process with a failing status (ASan and UBSan 1, LeakSanitizer 23), on
# stderr. Every program of the build carries the suppressions itself
# (tests/sanitize/SanitizerDefaults.cpp.in); the environment below is for
# the programs InstallTest builds out of the tree.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build="${AURA_SANITIZE_BUILD_DIR:-$root/build-asan}"
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
# clang at -O1 -g1 (line tables: reports still name file and line) compiles
# instrumented code at about the plain GCC build's cost; GCC's instrumented
# compile took 1.4-1.8 times that (docs/testing.md).
cmake -S "$root" -B "$build" -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" -DAURA_WERROR=ON -DAURA_SANITIZE=ON -DAURA_BUILD_BENCH=OFF \
  "${launcher[@]}" >/dev/null
export LSAN_OPTIONS="suppressions=$root/tests/sanitize/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="print_stacktrace=1"
cmake --build "$build" -j"$(nproc)"
ctest --test-dir "$build" --output-on-failure -j"$(nproc)" --timeout 900 "$@"
