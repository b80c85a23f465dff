#!/usr/bin/env bash
# Renders the README's gallery: every case of tests/golden/cases.txt (the same scenes and
# options as the golden tests) at 320x240 into docs/scenes/NAME.png.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/configure.sh
cmake --build build -j"$(nproc)" --target linea
mkdir -p docs/scenes
grep -v '^#' tests/golden/cases.txt | while read -r name scene args; do
  [ -n "$name" ] || continue
  scene="${scene/\$SHARED/../shared}"
  # shellcheck disable=SC2086  # the options are words
  ./build/bin/linea render "$scene" -o "docs/scenes/$name.png" --size 320x240 $args </dev/null
done
