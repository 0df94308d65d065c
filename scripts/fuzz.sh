#!/usr/bin/env bash
# Runs each libFuzzer target of tests/fuzz for a bounded time (docs/reliability.md):
#   scripts/fuzz.sh BUILD_DIR SECONDS_PER_TARGET [TARGET...]
# Seed corpora: the shipped worlds (worlds/), the test data (tests/data, bad inputs included)
# and the inputs of fixed findings (tests/fuzz/regressions); the working corpus grows under BUILD_DIR/fuzz-corpus/TARGET and is kept between
# runs. A crash leaves its input as BUILD_DIR/fuzz-artifacts/TARGET/crash-* and fails the run.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="$1"
seconds="${2:-20}"
shift 2 || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(fuzz_world_yaml fuzz_urdf fuzz_sweep_spec)
ARTICOVER_SCRIPTS="$root/scripts" . "$root/scripts/sanitizer_env.sh"
# libFuzzer reports leaks itself; the GL stack is not loaded by these targets.
seeds_for() {
  case "$1" in
    fuzz_world_yaml) find "$root/worlds" "$root/tests/data" "$root/tests/fuzz" -name '*.yaml' ! -name 'spec_*' ;;
    fuzz_urdf) find "$root/worlds" "$root/tests/data" "$root/tests/fuzz" -name '*.urdf' ;;
    fuzz_sweep_spec) find "$root/experiments" "$root/tests/data" -name '*.yaml' \
                       \( -name 'spec_*' -o -path '*/experiments/*' \) ;;
  esac
}
status=0
for t in "${targets[@]}"; do
  bin="$build/tests/fuzz/$t"
  [ -x "$bin" ] || { echo "fuzz: $bin is missing (make fuzz builds it)" >&2; exit 2; }
  corpus="$build/fuzz-corpus/$t"
  artifacts="$build/fuzz-artifacts/$t"
  mkdir -p "$corpus" "$artifacts"
  seeds_for "$t" | while read -r f; do cp -n "$f" "$corpus/" 2>/dev/null || true; done
  echo "fuzz: $t for ${seconds}s ($(ls "$corpus" | wc -l) corpus files)"
  if ! "$bin" "$corpus" -max_total_time="$seconds" -timeout=20 -rss_limit_mb=2560 \
       -max_len=65536 -print_final_stats=1 -artifact_prefix="$artifacts/" \
       >"$build/fuzz-$t.log" 2>&1; then
    echo "fuzz: $t FAILED; input and log: $artifacts/, $build/fuzz-$t.log" >&2
    tail -40 "$build/fuzz-$t.log" >&2
    status=1
  else
    grep -E '^stat::number_of_executed_units|^stat::new_units_added' "$build/fuzz-$t.log" \
      | sed "s/^/fuzz: $t: /" || true
  fi
done
exit $status
