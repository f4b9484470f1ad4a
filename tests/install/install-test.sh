#!/usr/bin/env bash
# Installs the build tree into a temporary prefix, moves the prefix (it must
# be relocatable), and uses it as a user would: the installed programs find
# their default aura.cfg, pkg-config and find_package(Aura) build programs
# against it, and each of examples/ is built out of tree and run headless.
# Usage: install-test.sh BUILD_DIR SOURCE_DIR WORK_DIR
# CXX, CXXFLAGS and LDFLAGS, as for any build, reach the programs it builds
# (the sanitizer build sets them: its libaura needs instrumented programs).
set -euo pipefail
build=$1 source=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
work=$(cd "$work" && pwd -P)  # the programs print paths with symbolic links resolved
fail() { echo "install-test: FAIL: $*" >&2; exit 1; }

cmake --install "$build" --prefix "$work/staged" >"$work/install.log"
mv "$work/staged" "$work/prefix"
prefix="$work/prefix"
unset AURA_CONFIG
cd "$work"  # no ./config/aura.cfg here

# Relocatable: RUNPATH relative to the program, nothing of the build tree.
for program in "$prefix"/bin/aura-*; do
  runpath=$(readelf -d "$program" | sed -n 's/.*(\(RUNPATH\|RPATH\)).*\[\(.*\)\]/\2/p')
  [[ $runpath == '$ORIGIN/../lib' ]] || fail "$program: RUNPATH '$runpath' (expected \$ORIGIN/../lib)"
done
lib=$(ls "$prefix"/lib/libaura.so.*.*.*)
readelf -d "$lib" | grep -q 'RUNPATH\|RPATH' && fail "$lib has a RUNPATH"
[[ -f $prefix/share/aura/aura.cfg && -f $prefix/share/aura/sortlast.cfg ]] || fail "share/aura/ lacks the configs"

# --help names the installed default where it is now, and it is used.
help=$("$prefix/bin/aura-volume" --help)
grep -qF "else $prefix/share/aura/aura.cfg" <<<"$help" || fail "aura-volume --help does not name $prefix/share/aura/aura.cfg: $help"
for program in aura-ars aura-slave aura-display aura-launch; do
  "$prefix/bin/$program" --help | grep -qF "$prefix/share/aura/aura.cfg" || fail "$program --help does not name the installed aura.cfg"
done

# pkg-config: compile and run a program against the moved prefix.
cat >pc.cpp <<'CPP'
#include <iostream>
#include "aura/Config.h"
int main() { std::cout << aura::DefaultConfigPath() << "\n"; }
CPP
export PKG_CONFIG_PATH="$prefix/lib/pkgconfig"
# shellcheck disable=SC2046
"${CXX:-c++}" ${CXXFLAGS:-} pc.cpp -o pc $(pkg-config --cflags --libs aura) ${LDFLAGS:-}
found=$(LD_LIBRARY_PATH="$prefix/lib" ./pc)
[[ $found == "$prefix/share/aura/aura.cfg" ]] || fail "pkg-config program: default config '$found'"
echo "install-test: installed, relocated, pkg-config OK"

# The examples, each built out of tree with find_package(Aura) and run
# headless (OSMesa, the default context).
build_example() {
  cmake -S "$source/examples/$1" -B "$work/$1/build" -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_BUILD_TYPE=Release \
    >"$work/$1.log" 2>&1 && cmake --build "$work/$1/build" -j2 >>"$work/$1.log" 2>&1 ||
    { cat "$work/$1.log" >&2; fail "examples/$1 does not build against the installed Aura"; }
}
png_count() { find "$1" -name 'frame_*.png' | wc -l; }

build_example head-viewer
if [[ -f $source/data/ct-head.mhd ]]; then
  mkdir -p head && ln -sfn "$source/data" head/data  # the example reads data/ct-head.mhd
  (cd head && "$work/head-viewer/build/head-viewer" --frames 2 --size 96x96 --out frames --quiet) ||
    fail "head-viewer did not run"
  [[ $(png_count head/frames) == 2 ]] || fail "head-viewer wrote $(png_count head/frames) frames, not 2"
  # The same app as the master of a sort-last run of the installed programs
  # and aura.cfg: the master's size reaches the frames the display writes.
  (cd head && "$prefix/bin/aura-launch" -n 2 --display --out sortlast -- "$work/head-viewer/build/head-viewer" \
    --frames 2 --size 80x48 --quiet >"$work/sortlast.log" 2>&1) || { cat "$work/sortlast.log" >&2; fail "sort-last run failed"; }
  size=$(od -An -tu1 -j16 -N8 head/sortlast/frame_0001.png | tr -s ' ')
  [[ $size == " 0 0 0 80 0 0 0 48" ]] || fail "sort-last frame is not 80x48 (IHDR bytes:$size)"
else
  echo "install-test: data/ct-head.mhd missing (scripts/setup.sh makes it): head-viewer built, not run"
fi

# The plugin changes the image: the same boxes untinted and tinted differ.
build_example tint-plugin
cp "$source/examples/tint-plugin/tint.cfg" "$work/tint-plugin/"  # it names build/libaura_tint.so
"$prefix/bin/aura-volume" --boxes 8 --frames 1 --size 64x64 --out plain --quiet || fail "aura-volume (no plugin) failed"
"$prefix/bin/aura-volume" --config "$work/tint-plugin/tint.cfg" --boxes 8 --frames 1 --size 64x64 --out tinted --quiet \
  || fail "aura-volume with the tint plugin failed"
cmp -s plain/frame_0000.png tinted/frame_0000.png && fail "the tint plugin did not change the frame"

# Step() animates: every frame differs from the one before.
build_example animated-scene
"$work/animated-scene/build/animated-scene" --frames 3 --size 64x64 --out animated --quiet || fail "animated-scene failed"
[[ $(png_count animated) == 3 ]] || fail "animated-scene wrote $(png_count animated) frames, not 3"
cmp -s animated/frame_0000.png animated/frame_0001.png && fail "animated-scene: frames 0 and 1 are equal"
cmp -s animated/frame_0001.png animated/frame_0002.png && fail "animated-scene: frames 1 and 2 are equal"
echo "install-test: examples built out of tree and run"
