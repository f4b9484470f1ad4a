#!/usr/bin/env bash
# The seven mutations of issue #12 (item 8), each checked against a unit
# test of its own module: on a copy of the tree (the working tree's tracked
# and unignored files), built once, every module test must pass unmutated;
# then each mutation is applied alone, its test target rebuilt and run, and
# must fail; the file is restored before the next. Prints a table and exits
# non-zero if any mutation survives, does not apply, or a test fails
# unmutated. Not run by CI: it rebuilds and relinks the library twice per
# mutation (18 min wall on the shared 2-core machine with ccache, 1.7 min
# of CPU), and a mutation is a question about the suite, not about a commit.
#   scripts/mutations.sh [NAME...]     (default: all seven)
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
work="${AURA_MUTATIONS_DIR:-$root/build-mutations}"
tree="$work/tree"
build="$tree/build"

names=() files=() targets=() filters=() edits=()
# mutation NAME FILE TEST-TARGET GTEST-FILTER SED-SCRIPT
mutation() { names+=("$1") files+=("$2") targets+=("$3") filters+=("$4") edits+=("$5"); }
mutation over8-rounding src/core/compositing/OverKernels.cpp OverKernelsTest 'OverKernels.*' \
  's/const auto x = std::uint16_t(b \* t + 128);/const auto x = std::uint16_t(b * t + 127);/'
mutation avx2-half src/core/compositing/OverKernels.cpp OverKernelsTest 'OverKernels.*' \
  's/const __m256i half = _mm256_set1_epi16(128)/const __m256i half = _mm256_set1_epi16(127)/'
mutation perspective-z-side src/core/sortlast/VisibilityOrder.cpp VisibilityOrderTest 'VisibilityOrder.*' \
  's/return (view.eye\[a\] - plane) \* upward < 0.0;/return ((view.eye[a] - plane) * upward < 0.0) != (a == 2);/'
mutation binaryswap-first-round-side src/core/compositing/BinarySwapStrategy.cpp BinarySwapTest 'BinarySwap.*' \
  's/round.keep, x.partnerInFront ? Side::Front/round.keep, x.partnerInFront != (j == 0) ? Side::Front/'
mutation ghost-upper-z-face src/core/sortlast/BrickCrop.cpp BrickRenderOracleTest 'BrickRenderOracleCrop.*' \
  's/v.cropHi\[a\] = std::min(n, brick.hi\[a\] + ghost);/v.cropHi[a] = std::min(n, brick.hi[a] + ghost - (a == 2 ? 1 : 0));/'
mutation decoder-limit-plus-one src/core/net/Framing.cpp MessageCodecTest '*' \
  's/LoadAt<std::uint32_t>(p + 8) > maxPayload_)/LoadAt<std::uint32_t>(p + 8) > maxPayload_ + 1)/'
mutation run-piece-drops-last-pixel src/core/compositing/SparseRle.h SparseCodecTest 'SparseCodec.*' \
  's/unsigned(at \/ region.w), n, 1}, p);/unsigned(at \/ region.w), at + n == std::uint64_t(region.w) * region.h ? n - 1 : n, 1}, p);/'

selected=("$@")
picked() {
  ((${#selected[@]} == 0)) && return 0
  local s
  for s in "${selected[@]}"; do [ "$s" = "$1" ] && return 0; done
  return 1
}

echo "mutations: copying the tree to $tree"
rm -rf "$tree"
mkdir -p "$tree"
(cd "$root" && git ls-files -z --cached --others --exclude-standard | xargs -0 tar -c --) | tar -x -C "$tree"
[ -e "$root/data" ] && ln -sfn "$(readlink -f "$root/data")" "$tree/data"
# The flags of scripts/build.sh, so that ccache (if there) finds the objects.
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
cmake -S "$tree" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DAURA_WERROR=ON -DAURA_BUILD_BENCH=OFF \
  "${launcher[@]}" >/dev/null

# run TARGET FILTER: rebuild the test and run its filtered tests; the exit
# status is the test's (a build failure reports 2).
run() {
  cmake --build "$build" -j"$(nproc)" --target "$1" >"$work/build.log" 2>&1 || return 2
  (cd "$build/tests" && timeout 600 "./$1" --gtest_filter="$2" --gtest_brief=1 >"$work/test.log" 2>&1)
}

status=0
rows=()
for i in "${!names[@]}"; do
  picked "${names[$i]}" || continue
  name=${names[$i]} file=$tree/${files[$i]} target=${targets[$i]} filter=${filters[$i]}
  echo "mutations: $name: $target --gtest_filter=$filter"
  if run "$target" "$filter"; then clean=pass; else clean="FAIL (rc $?)"; status=1; fi
  cp "$file" "$work/original"
  sed -i "${edits[$i]}" "$file"
  if cmp -s "$file" "$work/original"; then
    mutant="NOT APPLIED"
    status=1
  elif run "$target" "$filter"; then
    mutant="SURVIVED"
    status=1
  elif [ $? -eq 2 ]; then
    mutant="BUILD FAILED ($work/build.log)"
    status=1
  else
    mutant="killed: $(grep -m1 -E '^\[  FAILED  \] [A-Za-z]' "$work/test.log" | sed 's/^\[  FAILED  \] //;s/ (.*//')"
  fi
  cp "$work/original" "$file"
  rows+=("$(printf '%-28s %-22s %-8s %s' "$name" "$target" "$clean" "$mutant")")
done
printf '%-28s %-22s %-8s %s\n' mutation test unmutated mutated
printf '%s\n' "${rows[@]}"
exit $status
