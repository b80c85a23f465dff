#!/usr/bin/env bash
# One run on a machine with a GPU: build, list the EGL devices, run the test suite on the GPU
# (LINEA_BACKEND=egl: the GPU-against-C++ math, the accuracy end-to-end tests and the goldens on
# the GPU's driver), run `linea bench --quick --backend egl` at 1920x1080, and write a short
# report, DIR/gpu-check.md, with the logs beside it.
#
# Every step runs even where an earlier one failed (except that nothing runs without a build),
# each within its share of --budget, and the report says what each step gave, what failed and
# what was not reached. Exit status: 0 all steps passed, 1 a step failed or was cut short, 2
# usage. Runs without a GPU too (against llvmpipe, with a warning in the report): small
# --size, --suites and --tests make that quick.
#
#   tools/gpu-check.sh                          # everything, results in gpu-check-results/
#   tools/gpu-check.sh --budget 560 --out "$OUT"  # within one 10-minute device call
#   tools/gpu-check.sh --build-dir build --size 320x240 --suites table1 --tests 'Gpu|Golden'
set -u

usage() {
  cat <<'EOF'
usage: tools/gpu-check.sh [options]
  --out DIR          where the report and logs go (default: $OUT where set, else
                     gpu-check-results)
  --build-dir DIR    the build to use or make (default: build-gpu-check); reused if configured
  --jobs N           build and test jobs (default: nproc)
  --device N         EGL device for the tests and the bench (default: linea's choice)
  --size WxH         bench image size (default 1920x1080)
  --suites LIST      bench suites (default: all of --quick)
  --tests REGEX      only the ctest tests matching REGEX (default: all but the fuzzers)
  --skip-tests       no test suite
  --skip-bench       no bench
  --budget SECONDS   wall time for everything (default 3600); steps get what is left
  -h, --help         this help
EOF
}

root="$(cd "$(dirname "$0")/.." && pwd)"
out="${OUT:-gpu-check-results}"
build="build-gpu-check"
jobs="$(nproc 2>/dev/null || echo 4)"
device=""
size="1920x1080"
suites=""
tests=""
skip_tests=0
skip_bench=0
budget=3600
while [ $# -gt 0 ]; do
  case "$1" in
    --out) out="${2:?--out needs a value}"; shift 2 ;;
    --build-dir) build="${2:?--build-dir needs a value}"; shift 2 ;;
    --jobs) jobs="${2:?--jobs needs a value}"; shift 2 ;;
    --device) device="${2:?--device needs a value}"; shift 2 ;;
    --size) size="${2:?--size needs a value}"; shift 2 ;;
    --suites) suites="${2:?--suites needs a value}"; shift 2 ;;
    --tests) tests="${2:?--tests needs a value}"; shift 2 ;;
    --skip-tests) skip_tests=1; shift ;;
    --skip-bench) skip_bench=1; shift ;;
    --budget) budget="${2:?--budget needs a value}"; shift 2 ;;
    -h|--help) usage; exit 0 ;;
    *) echo "gpu-check: unknown option '$1'" >&2; usage >&2; exit 2 ;;
  esac
done
case "$budget" in ''|*[!0-9]*) echo "gpu-check: --budget: expected seconds" >&2; exit 2 ;; esac
case "$jobs" in ''|*[!0-9]*) echo "gpu-check: --jobs: expected a number" >&2; exit 2 ;; esac
if [ -n "$device" ]; then
  case "$device" in *[!0-9]*) echo "gpu-check: --device: expected a number" >&2; exit 2 ;; esac
fi

cd "$root" || exit 1
case "$out" in /*) ;; *) out="$root/$out" ;; esac
case "$build" in /*) ;; *) build="$root/$build" ;; esac
mkdir -p "$out/logs" || exit 1
report="$out/gpu-check.md"
start=$(date +%s)
failed=0
declare -a rows=()  # "step|status|note" for the report's table

left() { echo $((budget - ($(date +%s) - start))); }
# A step's time limit: what is left of the budget less a reserve for the later steps, at most
# `cap` seconds.
limit_for() {
  local cap=$1 reserve=$2 l
  l=$(( $(left) - reserve ))
  [ "$l" -gt "$cap" ] && l=$cap
  echo "$l"
}
row() { rows+=("$1|$2|$3"); [ "$2" = ok ] || [ "$2" = skipped ] || failed=1; }
# Runs "$@" under `timeout` with stdout and stderr in logs/NAME.log; prints the exit status
# (124: the time limit).
run_logged() {
  local name=$1 secs=$2; shift 2
  if [ "$secs" -le 5 ]; then echo 125; return; fi
  timeout --kill-after=15 "$secs" "$@" >"$out/logs/$name.log" 2>&1
  echo $?
}
status_of() {  # exit status -> report word
  case "$1" in 0) echo ok ;; 124|137) echo "timed out" ;; 125) echo "not run (budget)" ;; *) echo "failed ($1)" ;; esac
}

linea_device_args=()
[ -n "$device" ] && linea_device_args=(--device "$device")

# ---- the machine ----
{
  echo "date: $(date -u +%Y-%m-%dT%H:%M:%SZ)"
  echo "host: $(uname -srm), $(nproc 2>/dev/null) CPUs"
  grep -m1 'model name' /proc/cpuinfo 2>/dev/null
  if command -v nvidia-smi >/dev/null 2>&1; then
    nvidia-smi --query-gpu=name,driver_version,memory.total --format=csv,noheader 2>&1
  fi
  if command -v lspci >/dev/null 2>&1; then lspci 2>/dev/null | grep -Ei 'vga|3d|display'; fi
  ls -l /dev/dri 2>&1 | sed 's/^/dri: /'
  echo "git: $(git -C "$root" rev-parse --short HEAD 2>/dev/null || echo unknown)"
  # The tests read the real models and the paper's data from ../shared beside the checkout.
  if [ -d "$root/../shared" ]; then echo "shared inputs: $(cd "$root/../shared" && pwd)"
  else echo "shared inputs: MISSING ($root/../shared): the tests that read them fail"; fi
} >"$out/logs/machine.log" 2>&1

# ---- build ----
linea="$build/bin/linea"
missing=""
for tool in cmake pkg-config c++; do command -v "$tool" >/dev/null 2>&1 || missing="$missing $tool"; done
if [ -n "$missing" ]; then
  row build "failed" "missing tools:$missing"
else
  generator=()
  if [ ! -f "$build/CMakeCache.txt" ] && command -v ninja >/dev/null 2>&1; then generator=(-G Ninja); fi
  launcher=()
  command -v ccache >/dev/null 2>&1 && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
  s=$(run_logged configure "$(limit_for 300 60)" cmake -S "$root" -B "$build" "${generator[@]}" \
        -DCMAKE_BUILD_TYPE=RelWithDebInfo "${launcher[@]}")
  if [ "$s" = 0 ]; then
    s=$(run_logged build "$(limit_for 1800 60)" cmake --build "$build" -j"$jobs")
    row build "$(status_of "$s")" "$(grep -m1 -E 'linea: (headless|OSMesa)' "$out/logs/configure.log" | sed 's/^-- //')"
  else
    row configure "$(status_of "$s")" "$(grep -m1 -iE 'error|could not|not found' "$out/logs/configure.log")"
  fi
fi

if [ ! -x "$linea" ]; then
  row "everything else" "not run" "no linea binary at $linea"
else
  # ---- EGL devices and the context linea takes ----
  s=$(run_logged devices "$(limit_for 60 30)" "$linea" render --list-devices)
  row "EGL devices" "$(status_of "$s")" "logs/devices.log"
  plate="$root/models/plate2.gltf"
  s=$(run_logged context "$(limit_for 120 30)" env LINEA_BACKEND=egl "$linea" render "$plate" \
        -o "$out/plate2-egl.png" --size 320x240 --json "${linea_device_args[@]}")
  renderer=$(sed -n 's/^ *"renderer": "\(.*\)",*$/\1/p' "$out/logs/context.log" | head -1)
  platform=$(sed -n 's/^ *"platform": "\(.*\)",*$/\1/p' "$out/logs/context.log" | head -1)
  version=$(sed -n 's/^ *"gl_version": "\(.*\)",*$/\1/p' "$out/logs/context.log" | head -1)
  reset=$(sed -n 's/^ *"gl_reset_notification": \([a-z]*\),*$/\1/p' "$out/logs/context.log" | head -1)
  software=""
  grep -q 'software rasteriser' "$out/logs/context.log" && software=" **(software rasteriser, not a GPU)**"
  row "EGL render" "$(status_of "$s")" "${renderer:-?} through ${platform:-?}${software}"

  # ---- the test suite on the GPU ----
  if [ "$skip_tests" = 1 ]; then
    row tests skipped "--skip-tests"
  else
    ctest_args=(--test-dir "$build" -j"$jobs" -V -LE fuzz)
    [ -n "$tests" ] && ctest_args+=(-R "$tests")
    # The bench needs its share: keep 40% of what is left for it unless it is skipped.
    reserve=30
    [ "$skip_bench" = 0 ] && reserve=$(( $(left) * 2 / 5 ))
    s=$(run_logged tests "$(limit_for 3000 "$reserve")" env LINEA_BACKEND=egl \
          ${device:+LINEA_EGL_DEVICE=$device} ctest "${ctest_args[@]}")
    summary=$(grep -E 'tests passed|No tests were found' "$out/logs/tests.log" | tail -1)
    row tests "$(status_of "$s")" "${summary:-no summary (cut short?)}"
  fi

  # ---- the bench ----
  if [ "$skip_bench" = 1 ]; then
    row bench skipped "--skip-bench"
  else
    bench_args=(bench --quick --backend egl --size "$size" -o "$out/bench" "${linea_device_args[@]}")
    [ -n "$suites" ] && bench_args+=(--suites "$suites")
    s=$(run_logged bench "$(limit_for 3000 10)" "$linea" "${bench_args[@]}")
    row bench "$(status_of "$s")" "linea ${bench_args[*]}"
  fi
fi

# ---- the report ----
{
  echo "# linea gpu-check"
  echo
  echo '```'
  cat "$out/logs/machine.log"
  echo '```'
  echo
  echo "| step | result | |"
  echo "|---|---|---|"
  for r in "${rows[@]}"; do
    IFS='|' read -r a b c <<<"$r"
    echo "| $a | $b | ${c//|/\\|} |"
  done
  echo
  echo "Wall time $(( $(date +%s) - start )) s of a budget of $budget s. Logs: logs/."
  if [ -n "${renderer:-}" ]; then
    echo
    echo "OpenGL through EGL: ${renderer}, ${version:-?} (${platform:-?}); reset notification: ${reset:-?}.${software}"
  fi
  if [ -s "$out/logs/devices.log" ]; then
    echo
    echo "## EGL devices"
    echo
    echo '```'
    cat "$out/logs/devices.log"
    echo '```'
  fi
  if [ -s "$out/logs/tests.log" ]; then
    echo
    echo "## Tests with LINEA_BACKEND=egl"
    echo
    failures=$(sed -n '/The following tests FAILED/,$p' "$out/logs/tests.log" | grep -E '^\s+[0-9]+ - ')
    if [ -n "$failures" ]; then
      echo "Failed:"
      echo
      echo '```'
      echo "$failures"
      echo '```'
    fi
    skipped=$(grep -oE '\[  SKIPPED \] [A-Za-z][^ ]* \([0-9]+ ms\)' "$out/logs/tests.log" |
      sort -u | wc -l)
    echo "Skipped test cases: $skipped (reasons in logs/tests.log)."
    echo
    # What the tests print of their own: the accuracy of the GPU against the C++ math, the
    # context, the limits (lines tagged like "[ points   ]"), one of each.
    echo "Measured by the tests on this device:"
    echo
    echo '```'
    grep -E '^[0-9]+: \[ [a-z][a-z ]*\] ' "$out/logs/tests.log" | sed 's/^[0-9]*: //' |
      grep -vE '^\[ +(RUN|OK|PASSED|FAILED|SKIPPED) +\]' | awk '!seen[$0]++' | head -60
    echo '```'
  fi
  if [ -f "$out/bench/report.md" ]; then
    echo
    echo "## Bench (linea bench --quick --backend egl, $size)"
    echo
    # The bench's own header and goals; the tables follow in bench/report.md.
    awk 'NR >= 3 && /^## / && !/^## Goals/ { exit } NR >= 3 { print }' "$out/bench/report.md"
    echo "The tables: bench/report.md."
  elif [ -s "$out/logs/bench.log" ]; then
    echo
    echo "## Bench"
    echo
    echo '```'
    tail -20 "$out/logs/bench.log"
    echo '```'
  fi
} >"$report"
echo "gpu-check: wrote $report" >&2
exit "$failed"
