#!/usr/bin/env bash
# Quick start, command 2: set up, build and run the whole test suite, twice:
# a Release build, then an ASan+UBSan build (separate build trees).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
jobs="$(nproc)"
for kind in release asan; do
  build="$("$root/scripts/setup.sh" "$kind")"
  echo "== ctest ($kind) ==" >&2
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --test-dir "$build" --output-on-failure -j "$jobs"
done
