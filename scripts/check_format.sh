#!/usr/bin/env bash
# Fails (exit 1) when a tracked C++ file differs from what clang-format (.clang-format) makes of
# it, listing each such file; `scripts/check_format.sh --fix` rewrites them instead.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
mapfile -t files < <(git ls-files '*.cc' '*.h' '*.cpp' '*.hpp')
if [ "${1:-}" = "--fix" ]; then
  clang-format -i "${files[@]}"
  exit 0
fi
bad=0
for f in "${files[@]}"; do
  if ! clang-format --dry-run --Werror "$f" > /dev/null 2>&1; then
    echo "format: $f differs from clang-format (scripts/check_format.sh --fix)"
    bad=$((bad + 1))
  fi
done
echo "format: $((${#files[@]} - bad)) passed, $bad failed"
[ "$bad" -eq 0 ]
