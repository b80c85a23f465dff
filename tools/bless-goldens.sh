#!/usr/bin/env bash
# Re-blesses the golden regression renders: renders every case of tests/golden/cases.txt and
# writes it over tests/golden/NAME.png. Look at the changed images (git diff --stat, or the
# pictures) before committing them: a golden is only as good as the render it was blessed from.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/configure.sh
cmake --build build -j"$(nproc)"
# Goldens are Mesa llvmpipe's through OSMesa (what CI renders with), whatever LINEA_BACKEND
# the shell has.
LINEA_BACKEND=osmesa LINEA_BLESS_GOLDENS=1 ctest --test-dir build -j"$(nproc)" -R '^Scenes/Golden\.' "$@"
git status --short tests/golden
