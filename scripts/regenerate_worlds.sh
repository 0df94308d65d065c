#!/usr/bin/env bash
# Regenerates the shipped worlds under worlds/ with the C++ world builder
# (`articover generate KIND --canonical`), which also checks each world's geometry and loads it.
#   bash scripts/regenerate_worlds.sh [ARTICOVER]   (default: build/bin/articover)
# Afterwards `git diff worlds/` shows what an edit of sim/src/generator/ changed.
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${1:-build/bin/articover}
[ -x "$bin" ] || { echo "regenerate_worlds: $bin not found (build the articover target)" >&2; exit 1; }
for kind in cupboard kitchen office compat_cupboard apartment; do
  "$bin" generate "$kind" --canonical --out "worlds/$kind"
done
