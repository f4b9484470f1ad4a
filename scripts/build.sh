#!/usr/bin/env bash
# Configures and builds Aura into build/ (after scripts/setup.sh). Warnings
# in Aura's own code are errors here.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build="${AURA_BUILD_DIR:-$root/build}"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DAURA_WERROR=ON >/dev/null
cmake --build "$build" -j"$(nproc)"
