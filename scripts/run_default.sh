#!/usr/bin/env bash
# The default job of `make run`, headless (Mesa llvmpipe without a GPU): the closed loop on the
# kitchen with the paper's planner, snapshots, and a coverage plot.
# Usage: run_default.sh BUILD_DIR OUT_DIR
set -euo pipefail
BUILD=${1:-build}; OUT=${2:-results/kitchen}
CLI="$BUILD/bin/articover"
WORLD=worlds/kitchen/kitchen.yaml
mkdir -p "$OUT"
"$CLI" info "$WORLD" > "$OUT/info.txt"

PLANNER=greedy-panorama
"$CLI" run "$WORLD" --planner "$PLANNER" --seed 1 --snapshots --max-steps 12 --out "$OUT"

# Debian's python3 with python3-matplotlib (scripts/setup.sh installs it).
/usr/bin/python3 scripts/plot_coverage.py "$OUT" --out "$OUT/coverage.png"
echo "make run: planner $PLANNER; log $OUT/steps.csv (+ steps.jsonl, timings.csv, manifest.json);"
echo "          pictures $OUT/snapshots/ (camera and top view per step, final_top.png) and $OUT/coverage.png"
