#!/usr/bin/env bash
# The README's pictures of linea view, made by linea view itself in a virtual display:
# docs/view/cafeteria.png (the window with its overlay and the keys shown) and
# docs/view/debug-views.png (the nine debug views side by side; needs oiiotool from
# openimageio-tools to tile them).
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/configure.sh
cmake --build build -j"$(nproc)" --target linea
mkdir -p docs/view
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
xvfb=(xvfb-run -a -s "-screen 0 1280x1024x24")
"${xvfb[@]}" ./build/bin/linea view models/cafeteria.gltf --size 960x600 --frames 2 --keys H \
  --screenshot-overlay --screenshot docs/view/cafeteria.png </dev/null
"${xvfb[@]}" ./build/bin/linea view models/cafeteria.gltf --size 320x200 --frames 9 \
  --keys "V V V V V V V V" --screenshot "$tmp/view-%d.png" </dev/null
oiiotool "$tmp"/view-{0,1,2,3,4,5,6,7,8}.png --mosaic 3x3 -o docs/view/debug-views.png
echo "make-view-docs: wrote docs/view/cafeteria.png and docs/view/debug-views.png"
