#!/usr/bin/env bash
# Builds everything with AddressSanitizer and UBSan into build-asan/ and runs the whole test
# suite there (the fuzzers have their own sanitized build: tools/fuzz.sh). Leak checking is off:
# Mesa's llvmpipe keeps allocations until exit by design; ASan still reports every invalid
# access, and UBSan stops at the first undefined behaviour.
set -euo pipefail
cd "$(dirname "$0")/.."
if [ ! -f build-asan/CMakeCache.txt ]; then
  cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DLINEA_SANITIZE=ON \
    -DLINEA_WERROR=OFF >/dev/null  # gcc warns falsely in std headers under ASan
fi
cmake --build build-asan -j"$(nproc)"
export ASAN_OPTIONS=detect_leaks=0:abort_on_error=1:strict_string_checks=1
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
ctest --test-dir build-asan --output-on-failure -j"$(nproc)" -LE fuzz "$@"
