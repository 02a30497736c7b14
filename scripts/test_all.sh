#!/usr/bin/env bash
# Quick start, command 2: set up, build and run the whole test suite, twice:
# a Release build, then an ASan+UBSan build (separate build trees).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
jobs="$(nproc)"
for kind in release asan; do
  build="$("$root/scripts/setup.sh" "$kind")"
  echo "== ctest ($kind) ==" >&2
  # No OpenMP (ViSP) or TBB (OpenCV) worker pools: vantage runs single-threaded per process, and
  # threads still alive at exit sometimes crashed LeakSanitizer's exit-time scan ("Tracer caught
  # signal 11"), failing a test that had passed.
  OMP_NUM_THREADS=1 OPENCV_FOR_THREADS_NUM=1 \
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --test-dir "$build" --output-on-failure -j "$jobs"
done
