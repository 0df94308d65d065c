#!/usr/bin/env bash
# The default kitchen job of `make run`, headless. Usage: run_default.sh BUILD_DIR OUT_DIR
set -euo pipefail
BUILD=${1:-build}; OUT=${2:-results/kitchen}
mkdir -p "$OUT"
"$BUILD/bin/articover" info worlds/kitchen/kitchen.yaml > "$OUT/info.txt"
"$BUILD/bin/articover" render worlds/kitchen/kitchen.yaml --pose 0.0,-1.2,1.4,90,15 \
  --out "$OUT/kitchen_view.png"
echo "make run: results in $OUT/ (kitchen_view.png, info.txt)"
