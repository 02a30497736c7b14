#!/usr/bin/env bash
# Quick start, command 2: set up, build and run the whole test suite: the format check, a
# Release build (warnings are errors) with its tests and the install check (an installed,
# moved prefix runs and a separate project builds against it), an ASan+UBSan build with its
# tests, then every file parser fuzzed for FUZZ_SECONDS (10 here) under Clang, ASan and UBSan
# (scripts/fuzz.sh; separate build trees).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
jobs="$(nproc)"
export VANTAGE_WERROR=ON
# Installs the packages (clang-format among them) and builds; the format check then fails fast.
build="$("$root/scripts/setup.sh" release)"
"$root/scripts/check_format.sh"
for kind in release asan; do
  [ "$kind" = asan ] && build="$("$root/scripts/setup.sh" asan)"
  echo "== ctest ($kind) ==" >&2
  # No OpenMP (ViSP) or TBB (OpenCV) worker pools: vantage runs single-threaded per process, and
  # threads still alive at exit sometimes crashed LeakSanitizer's exit-time scan ("Tracer caught
  # signal 11"), failing a test that had passed.
  OMP_NUM_THREADS=1 OPENCV_FOR_THREADS_NUM=1 \
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --test-dir "$build" --output-on-failure -j "$jobs"
  if [ "$kind" = release ]; then
    OMP_NUM_THREADS=1 OPENCV_FOR_THREADS_NUM=1 "$root/scripts/check_install.sh" "$build"
  fi
done
echo "== fuzz ==" >&2
FUZZ_SECONDS="${FUZZ_SECONDS:-10}" FUZZ_SEED="${FUZZ_SEED:-1}" "$root/scripts/fuzz.sh"
