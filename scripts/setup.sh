#!/usr/bin/env bash
# Installs Aura's build dependencies and the demo/test scans from Debian's
# packages (only what is missing), then prepares data/ from the scans.
# Idempotent and quiet when everything is present.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)

# libssl-dev gives the hello its HMAC-SHA256 (libcrypto) and <Server tls>
# its TLS (libssl); openssl (the command) makes the tests' certificates
# (scripts/make-test-certificates.sh). libgdcm-dev reads
# DICOM, nlohmann-json3-dev ParaView presets; dcmtk's dump2dcm writes the
# tests' DICOM series.
packages=(
  build-essential cmake pkg-config
  libosmesa6-dev libegl-dev libegl1-mesa-dev libgl-dev libglfw3-dev libglm-dev
  libtinyxml2-dev libboost-dev libpng-dev zlib1g-dev libcli11-dev liblz4-dev libssl-dev openssl
  libgtest-dev libgmock-dev libbenchmark-dev
  libgdcm-dev dcmtk nlohmann-json3-dev
  invesalius-examples mricron-data libvolpack1-dev
  # The cross-host tests (scripts/netns-cluster.sh, tests/apps/MultiHostTest):
  # namespaces, an sshd per emulated host, and mpirun. libopenmpi-dev (mpi.h,
  # libmpi) and openmpi-bin (mpirun) for the MPI transport of compositing
  # (<SortLast transport="mpi">, AURA_WITH_MPI) and its tests, which run
  # the slaves under mpirun.
  iproute2 openssh-server openssh-client openmpi-bin libopenmpi-dev
  # The interactive display (docs/interactive.md): JPEG frames for the browser
  # viewer; its test drives chromium (puppeteer-core from npm, tests/browser).
  # The window's test (tests/displayserver/WindowViewerTest) runs Xvfb, drags
  # with xdotool, grabs the window with ImageMagick's import and closes it
  # through libX11 as a window manager would; the window itself waits on
  # its X connection's fd (GlfwContext, Xlib.h).
  libturbojpeg0-dev chromium nodejs xvfb xdotool imagemagick libx11-dev
  # The fuzz targets (tests/fuzz, scripts/fuzz.sh): libFuzzer, ASan, UBSan.
  clang-14 libclang-rt-14-dev
  # bench/'s fault and soak scripts, and the test of the soak's verdicts.
  python3
)
# Debian's npm, unless the installed nodejs brings its own (it then conflicts).
command -v npm >/dev/null || packages+=(npm)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}"
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

data="$root/data"
mkdir -p "$data"

# CT head: Cranium.inv3 is a gzip tar whose main.plist gives shape (z, y, x),
# dtype and spacing; matrix.dat is the raw int16 array. We keep the voxels
# as they are and write a MetaImage and a detached NRRD header beside them.
ct_src=/usr/share/doc/invesalius-examples/examples/Cranium.inv3
if [ ! -f "$data/ct-head.mhd" ] || [ "$ct_src" -nt "$data/ct-head.mhd" ]; then
  tmp=$(mktemp -d)
  tar -xzf "$ct_src" -C "$tmp" --wildcards '*/main.plist' '*/matrix.dat'
  plist=$(tr -d ' \t\n\r' < "$tmp"/*/main.plist)
  shape=$(sed -n 's|.*<key>shape</key><array><integer>\([0-9]*\)</integer><integer>\([0-9]*\)</integer><integer>\([0-9]*\)</integer>.*|\1 \2 \3|p' <<<"$plist")
  read -r nz ny nx <<<"$shape"
  [ -n "${nx:-}" ] || { echo "setup: $ct_src: main.plist has no matrix shape" >&2; exit 1; }
  spacing=$(sed -n 's|.*<key>spacing</key><array><real>\([^<]*\)</real><real>\([^<]*\)</real><real>\([^<]*\)</real>.*|\1 \2 \3|p' <<<"$plist")
  read -r sx sy sz <<<"$spacing"
  [ -n "${sz:-}" ] || { echo "setup: $ct_src: main.plist has no spacing" >&2; exit 1; }
  grep -q '<key>dtype</key><string>int16</string>' <<<"$plist" || { echo "setup: $ct_src: expected dtype int16" >&2; exit 1; }
  expected=$((nx * ny * nz * 2))
  actual=$(stat -c %s "$tmp"/*/matrix.dat)
  [ "$actual" -eq "$expected" ] || { echo "setup: $ct_src: matrix.dat has $actual bytes, expected $expected" >&2; exit 1; }
  mv "$tmp"/*/matrix.dat "$data/ct-head.raw"
  gzip -c -1 "$data/ct-head.raw" > "$data/ct-head.raw.gz"
  cat > "$data/ct-head.mhd" <<MHD
ObjectType = Image
NDims = 3
DimSize = $nx $ny $nz
ElementType = MET_SHORT
ElementSpacing = $sx $sy $sz
ElementByteOrderMSB = False
ElementDataFile = ct-head.raw
MHD
  # A detached NRRD header: encoding, data file.
  nrrd_header() {
    printf 'NRRD0004\ntype: int16\ndimension: 3\nsizes: %s %s %s\nspacings: %s %s %s\nendian: little\nencoding: %s\ndata file: %s\n' \
      "$nx" "$ny" "$nz" "$sx" "$sy" "$sz" "$1" "$2"
  }
  nrrd_header raw ct-head.raw > "$data/ct-head.nhdr"
  nrrd_header gzip ct-head.raw.gz > "$data/ct-head-gz.nhdr"
  rm -rf "$tmp"
  echo "setup: data/ct-head.{mhd,nhdr,raw} ($nx x $ny x $nz int16, spacing $sx $sy $sz)"
fi

# MRI heads (NIfTI-1, gzip) are read directly; link them for stable paths.
ln -sf /usr/share/mricron/templates/ch2.nii.gz "$data/mri-head.nii.gz"
ln -sf /usr/share/mricron/templates/ch2better.nii.gz "$data/mri-head-hires.nii.gz"
# Small MRI brain: 128 x 128 x 84 uint8 after a 62-byte header (raw).
ln -sf /usr/share/doc/libvolpack1-dev/examples/brainsmall.den "$data/brainsmall.den"

# The browser test's puppeteer-core, as tests/browser/package-lock.json pins
# it (its install downloads no browser: the test drives Debian's chromium).
browser="$root/tests/browser"
if [ ! -f "$browser/node_modules/.package-lock.json" ] ||
   [ "$browser/package-lock.json" -nt "$browser/node_modules/.package-lock.json" ]; then
  echo "setup: installing tests/browser's node modules"
  (cd "$browser" && npm ci --no-audit --no-fund --ignore-scripts --loglevel=error >/dev/null)
fi
