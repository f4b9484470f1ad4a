#!/usr/bin/env bash
# scripts/check-layers.sh must fail on a broken rule, not only pass on the
# real tree: copy it into a tiny tree and plant one bad include per rule.
set -euo pipefail
source_dir=$1
tree=$(mktemp -d)
trap 'rm -rf "$tree"' EXIT

mkdir -p "$tree/scripts" "$tree/include/aura" "$tree/src/core/base" "$tree/src/core/net" \
  "$tree/src/core/config" "$tree/src/processors" "$tree/src/displayserver"
cp "$source_dir/scripts/check-layers.sh" "$tree/scripts/"
printf '# may include: (nothing)\n' >"$tree/src/core/base/CMakeLists.txt"
printf '# may include: base\n' >"$tree/src/core/net/CMakeLists.txt"
printf '# may include: base\n' >"$tree/src/core/config/CMakeLists.txt"
printf '#include "core/base/Bytes.h"\n' >"$tree/src/core/net/Good.cpp"

expect() {  # expect <exit status> <text the output must hold>
  local status=0 output
  output=$(bash "$tree/scripts/check-layers.sh" 2>&1) || status=$?
  if [ "$status" != "$1" ] || ! grep -qF -- "$2" <<<"$output"; then
    echo "expected exit $1 and \"$2\", got exit $status:"
    echo "$output"
    exit 1
  fi
}

expect 0 "every include follows the layer rules"

printf '#include "aura/Config.h"\n' >"$tree/src/core/net/Bad.cpp"
expect 1 "src/core/net/Bad.cpp:1: net/ includes aura/Config.h (layer config); net/ may include: base"
rm "$tree/src/core/net/Bad.cpp"

printf '#include "processors/registration.h"\n' >"$tree/src/core/config/Bad.cpp"
expect 1 "src/core includes processors/registration.h"
rm "$tree/src/core/config/Bad.cpp"

printf '#include "displayserver/FrameAssembly.h"\n' >"$tree/src/processors/Bad.cpp"
expect 1 "processors never include the display server"
rm "$tree/src/processors/Bad.cpp"

printf '#include <GL/gl.h>\n' >"$tree/include/aura/Error.h"
expect 1 "the public API holds no GL, Boost, tinyxml2, CLI11 or src/ header"
rm "$tree/include/aura/Error.h"

printf '#pragma once\n' >"$tree/include/aura/Unlisted.h"
expect 1 "include/aura/Unlisted.h: not in scripts/check-layers.sh's table of public headers"
rm "$tree/include/aura/Unlisted.h"

expect 0 "every include follows the layer rules"
echo "check-layers fails on each broken rule"
