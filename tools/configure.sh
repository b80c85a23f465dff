#!/usr/bin/env bash
# Configures build/ as the project's own scripts use it: RelWithDebInfo, Ninja, and warnings as
# errors (LINEA_WERROR, which is off for anyone else's build: a packager's flags or a newer
# compiler must not turn a harmless warning into a failed build). Runs only when build/ has no
# cache yet, unless --force.
set -euo pipefail
cd "$(dirname "$0")/.."
if [ "${1:-}" = "--force" ] || [ ! -f build/CMakeCache.txt ]; then
  cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DLINEA_WERROR=ON
fi
