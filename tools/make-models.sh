#!/usr/bin/env bash
# Regenerates models/*.gltf from linea's scene generators (src/scene/scene_generators.cpp):
# deterministic, so an unchanged generator rewrites the same bytes. The scene tests check that
# the committed files match the generators; run this after changing one, and commit both.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/configure.sh
cmake --build build -j"$(nproc)" --target linea
for name in $(./build/bin/linea scene --list | awk '{print $1}'); do
  ./build/bin/linea scene "$name" -o "models/$name.gltf"
done
