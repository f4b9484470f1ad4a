#!/usr/bin/env bash
# Fault survival: kills (SIGKILL) or freezes (SIGSTOP) each role of a
# 4-slave sort-last session at 128x128 at a random frame, --runs times
# (default 20) per role and kind, and checks that the display and the
# master name the victim within Server.timeoutMs + 1 s, that every process
# exits (non-zero where the session failed) with none left over, and that
# no partial frame is written (bench/faults.py has the rules). Prints the
# table role x kind: passes/runs.
#
#   bench/faults.sh [--runs 20] [--roles "slave display ars master"] [--kinds "kill stop"]
#                   [--timeout-ms 5000] [--seed N] [--build build] [--out out/faults] [--keep]
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"
source bench/lib.sh
build=$(build_from_args "$@")
require_binaries faults "$build" aura-launch aura-ars aura-volume aura-slave aura-display
[ -f data/mri-head.nii.gz ] || bash scripts/setup.sh
exec python3 bench/faults.py "$@"
