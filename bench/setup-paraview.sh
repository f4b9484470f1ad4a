#!/usr/bin/env bash
# Installs what the ParaView/IceT comparison benchmarks need from Debian's
# packages (only what is missing): ParaView (pvbatch, IceT headers and
# libraries), Open MPI (mpirun, mpi.h), Xvfb (Debian's ParaView renders
# through GLX only: no OSMesa or EGL build, so pvbatch needs an X server even
# off screen) and PIL (the side-by-side image). Benchmark-only: nothing in
# the build or the test suite needs these. Idempotent and quiet when
# everything is present.
set -euo pipefail

packages=(paraview python3-paraview paraview-dev mpi-default-bin mpi-default-dev xvfb xauth python3-pil)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup-paraview: installing ${missing[*]}"
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
