#!/usr/bin/env bash
# Fails if any C++ source differs from .clang-format (clang-format 14, Debian 12).
set -euo pipefail
cd "$(dirname "$0")/.."
command -v clang-format >/dev/null || bash scripts/setup.sh
mapfile -t files < <(git ls-files '*.cpp' '*.h' '*.hpp')
[ ${#files[@]} -eq 0 ] && { echo "format: no sources"; exit 0; }
bad=0
for f in "${files[@]}"; do
  if ! clang-format --dry-run --Werror "$f" >/dev/null 2>&1; then echo "format: $f needs clang-format"; bad=1; fi
done
[ $bad -eq 0 ] && echo "format: ${#files[@]} files clean"
exit $bad
