#!/usr/bin/env bash
# The GPU-machine check of the performance targets (docs/performance.md, "On a real GPU"), as
# one script: build (Release), the GL test label, and `articover bench` on the NVIDIA EGL
# device. Everything it produces goes to $OUT (the folder copied back from the GPU machine):
# nvidia-smi.txt, egl.txt, configure.log, build.log, ctest_gl.log, bench.json, bench.md,
# bench.stderr, summary.txt.
#
# Usage (repository root; OUT must be set):  OUT=/some/dir scripts/device_bench.sh
# Options through the environment:
#   BUILD=build-device   build directory (reused when it already exists)
#   JOBS=$(nproc)        build parallelism
#   BENCH_ARGS=""        extra `articover bench` arguments (e.g. "--quick")
#   SKIP_TESTS=1         skip ctest -L gl
# Step limits (seconds): configure 120, build 420, ctest 300, bench 420; a step that fails or
# times out is recorded in summary.txt and the script goes on with what it can still do, so that
# whatever ran comes back. The machine cannot reach the network: the Debian packages of
# scripts/setup.sh must already be installed there (configure.log says which one is missing).
# Nothing in CI depends on this script.
set -uo pipefail
: "${OUT:?set OUT to the output folder}"
BUILD=${BUILD:-build-device}
JOBS=${JOBS:-$(nproc)}
BENCH_ARGS=${BENCH_ARGS:-}
mkdir -p "$OUT"
SUMMARY="$OUT/summary.txt"
: > "$SUMMARY"
note() { echo "$*" | tee -a "$SUMMARY"; }
step() {  # step NAME LIMIT_S LOG CMD...: runs CMD with a time limit, logs, records rc and time
  local name=$1 limit=$2 log=$3
  shift 3
  local t0=$SECONDS
  timeout --signal=TERM --kill-after=10 "$limit" "$@" > "$log" 2>&1
  local rc=$?
  note "$name: rc=$rc ($((SECONDS - t0)) s, limit $limit s, log $(basename "$log"))"
  return $rc
}

note "device_bench.sh on $(hostname) at $(date -u +%FT%TZ), git $(git rev-parse --short HEAD 2>/dev/null || echo '?')"
note "CPU: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ //'), $(nproc) CPUs"
if command -v nvidia-smi > /dev/null; then
  nvidia-smi > "$OUT/nvidia-smi.txt" 2>&1
  note "GPU: $(nvidia-smi --query-gpu=name,driver_version,memory.total --format=csv,noheader 2>/dev/null | head -1)"
else
  note "GPU: nvidia-smi not found"
fi
# Which EGL vendor libraries exist (the NVIDIA EGL device platform needs libEGL_nvidia).
ls /usr/share/glvnd/egl_vendor.d/ > "$OUT/egl.txt" 2>&1
ldconfig -p 2>/dev/null | grep -i -E 'libEGL|libGLES' >> "$OUT/egl.txt"

if ! step configure 120 "$OUT/configure.log" \
    cmake -S . -B "$BUILD" -DCMAKE_BUILD_TYPE=Release; then
  note "configure failed: see configure.log (missing packages? scripts/setup.sh lists them)"
  exit 1
fi
if ! step build 420 "$OUT/build.log" cmake --build "$BUILD" -j "$JOBS"; then
  # Without the test binaries the bench may still build: try the command alone.
  step build-articover 300 "$OUT/build_articover.log" \
      cmake --build "$BUILD" -j "$JOBS" --target articover articover-bench || exit 1
fi

if [ -z "${SKIP_TESTS:-}" ]; then
  step ctest-gl 300 "$OUT/ctest_gl.log" \
      ctest --test-dir "$BUILD" -L gl --output-on-failure -j "$JOBS"
  grep -E 'tests passed|tests failed' "$OUT/ctest_gl.log" | tail -1 | tee -a "$SUMMARY"
fi

# The bench: the default context order takes the EGL device platform first and hardware
# before software, i.e. the NVIDIA device; the renderer is checked below.
# shellcheck disable=SC2086
step bench 420 "$OUT/bench.stderr" \
    "$BUILD/bin/articover" bench --json "$OUT/bench.json" --markdown "$OUT/bench.md" $BENCH_ARGS
if [ -f "$OUT/bench.json" ]; then
  renderer=$(python3 -c "import json;print(json.load(open('$OUT/bench.json'))['machine']['gl'].get('renderer'))" 2>/dev/null)
  note "bench renderer: $renderer"
  case "$renderer" in
    *llvmpipe*|*softpipe*|None|"") note "WARNING: the bench did not run on the GPU" ;;
  esac
fi
note "done at $(date -u +%FT%TZ)"
