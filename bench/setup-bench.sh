#!/usr/bin/env bash
# Installs what bench/suite.sh needs beyond scripts/setup.sh, with apt-get
# and only when missing: python3 (the suite) and gnuplot (Debian's
# gnuplot-nox, no X: the plots). Quiet when both are there. Exits 1 when an
# install fails; suite.sh then goes on without plots (and says so), or stops
# without python3.
set -uo pipefail
missing=()
command -v python3 >/dev/null 2>&1 || missing+=(python3)
command -v gnuplot >/dev/null 2>&1 || missing+=(gnuplot-nox)
((${#missing[@]})) || exit 0
sudo=""
[ "$(id -u)" -eq 0 ] || sudo="sudo"
echo "setup-bench: installing ${missing[*]}"
if ! { $sudo apt-get update -qq &&
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null; }; then
  echo "setup-bench: could not install ${missing[*]}" >&2
  exit 1
fi
