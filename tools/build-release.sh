#!/usr/bin/env bash
# Builds linea as a user or packager would: Release (-O3), warnings not errors (LINEA_WERROR
# keeps its default, off), and renders the default scene with it as a smoke test. CI runs it
# so that an optimiser's false warning cannot break someone else's build unnoticed.
set -euo pipefail
cd "$(dirname "$0")/.."
type="${1:-Release}"
dir="build-$(echo "$type" | tr '[:upper:]' '[:lower:]')"
cmake -S . -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE="$type" >/dev/null
cmake --build "$dir" -j"$(nproc)"
mkdir -p out
"./$dir/bin/linea" render models/default.gltf -o "out/default-$type.png" --size 320x240
echo "build-release: $type built in $dir and rendered out/default-$type.png"
