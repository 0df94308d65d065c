#!/usr/bin/env bash
# Regenerates the golden of tests/determinism (determinism_test): the default kitchen run of
# scripts/run_default.sh (same options) on this machine's renderer, which must be Mesa llvmpipe
# (the CI renderer) for the golden to hold in CI. Run it only after an intended change of
# behaviour, and commit the golden with that change.
# Usage: update_determinism_golden.sh [BUILD_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${1:-build}
CLI="$BUILD/bin/articover"
GOLDEN=tests/determinism/golden/kitchen_seed1
[ -x "$CLI" ] || { echo "no $CLI: build the articover target first" >&2; exit 2; }
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT
# The same cache as the tests' (coverable bounds are computed there once).
export ARTICOVER_CACHE_DIR=${ARTICOVER_CACHE_DIR:-$BUILD/test-cache}
"$CLI" run worlds/kitchen/kitchen.yaml --planner greedy-panorama --seed 1 --snapshots \
  --max-steps 12 --out "$OUT/kitchen"
if ! grep -q '"renderer": "llvmpipe' "$OUT/kitchen/manifest.json"; then
  echo "the run's renderer is not Mesa llvmpipe (manifest.json): the golden would not hold in CI" >&2
  exit 1
fi
mkdir -p "$GOLDEN"
cp "$OUT/kitchen/steps.csv" "$GOLDEN/steps.csv"
(cd "$OUT/kitchen" && sha256sum observed_*.npy first_seen_*.npy) > "$GOLDEN/masks.sha256"
echo "updated $GOLDEN ($(($(wc -l < "$GOLDEN/steps.csv") - 1)) steps, $(wc -l < "$GOLDEN/masks.sha256") masks)"
