#!/usr/bin/env bash
# Fails (exit 1) when a tracked C++ file differs from what clang-format (.clang-format) makes of
# it, listing each such file; `scripts/check_format.sh --fix` rewrites them instead.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
if git rev-parse --is-inside-work-tree > /dev/null 2>&1; then
  mapfile -t files < <(git ls-files '*.cc' '*.h' '*.cpp' '*.hpp')
else  # a source tree without git (an unpacked archive)
  mapfile -t files < <(find src vision sim servo tests bench \( -name '*.cc' -o -name '*.h' \) | sort)
fi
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
