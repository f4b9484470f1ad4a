# shellcheck shell=bash
# Sourced by the bench/ wrappers (bash): what each of them checked alike.

# The value after --build among the arguments, else "build".
build_from_args() {
  local build=build i j
  for ((i = 1; i <= $#; i++)); do
    [ "${!i}" != --build ] || { j=$((i + 1)); build=${!j}; }
  done
  echo "$build"
}

# require_binaries TOOL BUILD BIN...: each BUILD/apps/BIN exists, or TOOL says
# which one is missing and the script exits 1.
require_binaries() {
  local tool=$1 build=$2 bin
  shift 2
  for bin in "$@"; do
    [ -x "$build/apps/$bin" ] || { echo "$tool: $build/apps/$bin missing: build Aura first (scripts/build.sh)" >&2; exit 1; }
  done
}
