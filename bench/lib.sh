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

# start_xvfb TOOL SIZE OUT: an Xvfb screen of (SIZE + 64)^2 on the first free
# display from :90, logging to OUT/xvfb.log and stopped when the script
# exits; sets xvfb_display. Debian's ParaView renders through GLX only, so
# pvbatch and pvpython need an X server even off screen (without one,
# pvpython dies in XSync). -noreset: by default the server resets when its
# last client leaves, and pvbatch's second connection (right after its first
# closes) is then refused ("bad X server connection").
start_xvfb() {
  local tool=$1 size=$2 out=$3 d=90
  while [ -e "/tmp/.X11-unix/X$d" ] || [ -e "/tmp/.X$d-lock" ]; do d=$((d + 1)); done
  Xvfb ":$d" -screen 0 "$((size + 64))x$((size + 64))x24" -nolisten tcp -noreset >"$out/xvfb.log" 2>&1 &
  xvfb_pid=$!
  trap 'kill "$xvfb_pid" 2>/dev/null || true' EXIT
  for _ in $(seq 50); do [ -e "/tmp/.X11-unix/X$d" ] && break; sleep 0.1; done
  [ -e "/tmp/.X11-unix/X$d" ] || { echo "$tool: Xvfb :$d did not start (see $out/xvfb.log)" >&2; exit 1; }
  xvfb_display=":$d"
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
