#!/usr/bin/env bash
# Checks that includes point one way (docs/architecture.md):
# - a file in src/core/<layer>/ includes only its own layer and the layers
#   named on the "# may include:" line of src/core/<layer>/CMakeLists.txt;
#   public headers count as the layer that implements them (table below);
# - src/core names no processor and not the display server;
# - src/processors never includes src/displayserver, nor the reverse;
# - include/aura holds no GL, Boost, tinyxml2 or CLI11 header and no src/ one.
# Prints one line per broken rule and exits 1 if there is any.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"

# The layer of each public header (include/aura/...).
declare -A public=(
  [aura/Error.h]=base [aura/Endpoint.h]=base [aura/Math.h]=base [aura/Fwd.h]=base [aura/Event.h]=base [aura/Image.h]=base
  [aura/Node.h]=scene [aura/Graph.h]=scene [aura/Scene.h]=scene [aura/Transform.h]=scene
  [aura/Camera.h]=scene [aura/Light.h]=scene [aura/Geometry.h]=scene [aura/Shape.h]=scene
  [aura/Appearance.h]=scene [aura/Texture.h]=scene [aura/TransferFunction.h]=scene [aura/Reactor.h]=scene
  [aura/Volume.h]=io [aura/Config.h]=config [aura/sdk/RenderTarget.h]=gl
  [aura/Environment.h]=runtime [aura/Viewport.h]=runtime [aura/Application.h]=runtime
  [aura/sdk/Frame.h]=runtime [aura/sdk/Processor.h]=runtime [aura/sdk/Plugin.h]=runtime
)

failures=0
fail() {
  echo "$1"
  failures=$((failures + 1))
}

# The layer's "# may include:" line, as a space-separated list.
allowed() {
  sed -n 's/^# may include: *//p' "src/core/$1/CMakeLists.txt"
}

for header in $(cd include && find aura -name '*.h' | sort); do
  [ -n "${public[$header]:-}" ] || fail "include/$header: not in scripts/check-layers.sh's table of public headers"
done

for dir in src/core/*/; do
  layer=$(basename "$dir")
  [ -f "$dir/CMakeLists.txt" ] || { fail "$dir: no CMakeLists.txt with a '# may include:' line"; continue; }
  grep -q '^# may include:' "$dir/CMakeLists.txt" || fail "$dir/CMakeLists.txt: no '# may include:' line"
  may=" $(allowed "$layer") "
  while IFS=: read -r file line text; do
    target=$(sed -n 's/^ *# *include *"\([^"]*\)".*/\1/p' <<<"$text")
    [ -n "$target" ] || continue
    case "$target" in
      processors/* | displayserver/*)
        fail "$file:$line: src/core includes $target (the core names no processor and not the display server)"
        continue ;;
      core/*)
        to=$(cut -d/ -f2 <<<"$target") ;;
      aura/*)
        to=${public[$target]:-}
        [ -n "$to" ] || { fail "$file:$line: $target is not a public header in the table"; continue; } ;;
      *)
        fail "$file:$line: include \"$target\" is neither core/ nor aura/"
        continue ;;
    esac
    [ "$to" = "$layer" ] && continue
    case "$may" in
      *" $to "* | *" $target "*) ;;
      *) fail "$file:$line: $layer/ includes $target (layer $to); $layer/ may include:$may" ;;
    esac
  done < <(grep -Hn '^ *# *include *"' "$dir"*.h "$dir"*.cpp 2>/dev/null || true)
done

while IFS=: read -r file line text; do
  fail "$file:$line: processors never include the display server: $text"
done < <(grep -Hn '^ *# *include *"displayserver/' src/processors/* || true)
while IFS=: read -r file line text; do
  fail "$file:$line: the display server never includes a processor: $text"
done < <(grep -Hn '^ *# *include *"processors/' src/displayserver/* || true)

while IFS=: read -r file line text; do
  fail "$file:$line: the public API holds no GL, Boost, tinyxml2, CLI11 or src/ header: $text"
done < <(grep -rHnE '^ *# *include *[<"](GL/|GLES|EGL/|KHR/|GLFW/|boost/|CLI/|tinyxml2|osmesa|core/|processors/|displayserver/)' include || true)

if ((failures)); then
  echo "check-layers: $failures include(s) break the layer rules (docs/architecture.md)"
  exit 1
fi
echo "check-layers: every include follows the layer rules"
