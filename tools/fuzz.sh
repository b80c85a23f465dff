#!/usr/bin/env bash
# Fuzzes the glTF and NFF loaders with libFuzzer under AddressSanitizer and UBSan (clang from
# Debian's packages): builds build-fuzz/ (clang, -DLINEA_FUZZ=ON), then runs each fuzzer for
# SECONDS on a corpus seeded from models/, ../shared and tests/fuzz/ (seeds and regressions).
#   tools/fuzz.sh            30 s per fuzzer (what ctest's fuzz_bounded test runs)
#   tools/fuzz.sh 3600 4     an hour each, 4 jobs in parallel: the long run
# A crash leaves its input in build-fuzz/crashes/; fix it, then keep the input under
# tests/fuzz/regressions/{gltf,nff}/ so that the scene tests replay it for ever.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-30}"
jobs="${2:-1}"
shared="$(cd .. && pwd)/shared"

if [ ! -f build-fuzz/CMakeCache.txt ]; then
  CC=clang CXX=clang++ cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DLINEA_FUZZ=ON -DLINEA_BUILD_TESTS=OFF -DLINEA_WERROR=OFF >/dev/null
fi
cmake --build build-fuzz --target gltf_fuzz nff_fuzz

mkdir -p build-fuzz/crashes
status=0
for target in gltf nff; do
  corpus="build-fuzz/corpus/$target"
  mkdir -p "$corpus"
  seeds=(tests/fuzz/regressions/$target)
  if [ "$target" = gltf ]; then
    seeds+=(models/default.gltf models/table1-cube.gltf models/table1-patch.gltf)
    for f in "$shared"/gltf-samples/*.gltf; do [ -e "$f" ] && seeds+=("$f"); done
  else
    seeds+=(tests/fuzz/seeds/nff/small.nff)
    for f in "$shared"/spd/balls_sf2.nff "$shared"/spd/tetra_sf6.nff; do [ -e "$f" ] && seeds+=("$f"); done
  fi
  for s in "${seeds[@]}"; do
    if [ -d "$s" ]; then
      find "$s" -maxdepth 1 -type f ! -name '*.md' -exec cp {} "$corpus/" \;
    elif [ -f "$s" ]; then
      cp "$s" "$corpus/"
    fi
  done
  echo "fuzz: $target for ${seconds}s ($(ls "$corpus" | wc -l) inputs in the corpus)"
  parallel=()
  # -jobs writes each job's output to fuzz-N.log in the working folder: only for the long run.
  [ "$jobs" -gt 1 ] && parallel=(-jobs="$jobs" -workers="$jobs")
  if ! ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
      "build-fuzz/bin/${target}_fuzz" -max_total_time="$seconds" "${parallel[@]}" \
      -max_len=1048576 -rss_limit_mb=4096 -timeout=20 -print_final_stats=1 \
      -artifact_prefix="build-fuzz/crashes/${target}-" "$corpus" 2>"build-fuzz/${target}.log"; then
    echo "fuzz: $target FOUND A PROBLEM; see build-fuzz/${target}.log and build-fuzz/crashes/" >&2
    tail -40 "build-fuzz/${target}.log" >&2
    status=1
  else
    grep -E "stat::number_of_executed_units|stat::peak_rss_mb" "build-fuzz/${target}.log" || true
  fi
done
exit $status
