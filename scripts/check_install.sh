#!/usr/bin/env bash
# Checks that `cmake --install` gives a usable, relocatable install:
#   scripts/check_install.sh [BUILD]   (default: build/, configured and built, e.g. by setup.sh)
# Installs BUILD into a temporary prefix and moves the prefix elsewhere, then runs the installed
# `vantage --version` and a short `vantage simulate` on the bundled default scenario, and
# builds and runs tests/install/consumer (find_package(vantage), vantage::placement) against the
# moved prefix. Builds nothing of BUILD itself. One line per check, then
# "install: N passed, M failed"; exits non-zero when a check failed.
set -uo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_arg="${1:-$root/build}"
if [ ! -f "$build_arg/CMakeCache.txt" ]; then
  echo "check_install: '$build_arg' is not a configured build directory" >&2
  exit 2
fi
build="$(cd "$build_arg" && pwd)"
tmp="$(mktemp -d "${TMPDIR:-/tmp}/vantage-install.XXXXXX")"
trap 'rm -rf "$tmp"' EXIT

passed=0
failed=0
# check NAME DESCRIPTION COMMAND...: runs COMMAND with its output in $tmp/NAME.log; on failure
# shows the end of that log.
check() {
  local name="$1" description="$2"
  shift 2
  if "$@" >"$tmp/$name.log" 2>&1; then
    echo "install: PASS $name: $description"
    passed=$((passed + 1))
  else
    echo "install: FAIL $name: $description"
    tail -n 25 "$tmp/$name.log" | sed 's/^/    /'
    failed=$((failed + 1))
  fi
}

# Installs, moves the prefix, and checks that the installed CMake files name neither the source
# tree, the build tree nor the prefix they were installed to.
install_and_move() {
  cmake --install "$build" --prefix "$tmp/prefix" || return 1
  mv "$tmp/prefix" "$tmp/moved" || return 1
  local files=("$tmp"/moved/lib*/cmake/vantage/*.cmake)
  if [ ! -f "${files[0]}" ]; then
    echo "no vantage CMake files under $tmp/moved/lib*/cmake/vantage"
    return 1
  fi
  if grep -nF -e "$root" -e "$build" -e "$tmp/prefix" "${files[@]}"; then
    echo "the installed CMake files above refer to the source tree, build tree or install prefix"
    return 1
  fi
  [ -x "$tmp/moved/bin/vantage" ] || { echo "no $tmp/moved/bin/vantage"; return 1; }
}

version() {
  local expected actual
  expected="vantage $(sed -n 's/^CMAKE_PROJECT_VERSION:[A-Z]*=//p' "$build/CMakeCache.txt")"
  actual="$("$tmp/moved/bin/vantage" --version)" || return 1
  echo "printed '$actual', expected '$expected'"
  [ "$actual" = "$expected" ]
}

# From a folder outside both trees, on the default scenario (found through the prefix).
simulate() {
  (cd "$tmp" && "$tmp/moved/bin/vantage" simulate --duration 1 --no-video --out "$tmp/out") ||
    return 1
  local f
  for f in timeline.csv events.csv summary.json; do
    [ -s "$tmp/out/$f" ] || { echo "missing or empty: $tmp/out/$f"; return 1; }
  done
}

consumer() {
  cmake -S "$root/tests/install/consumer" -B "$tmp/consumer" -DCMAKE_BUILD_TYPE=Release \
    -DCMAKE_PREFIX_PATH="$tmp/moved" -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF || return 1
  local found
  found="$(sed -n 's/^vantage_DIR:PATH=//p' "$tmp/consumer/CMakeCache.txt")"
  case "$found" in
    "$tmp/moved"/*) ;;
    *) echo "find_package(vantage) found '$found', not the moved prefix"; return 1 ;;
  esac
  cmake --build "$tmp/consumer" -j "$(nproc)" || return 1
  "$tmp/consumer/vantage_consumer" || return 1
  # The closed loop through the library, on the installed hallway.
  "$tmp/consumer/vantage_loop_consumer" "$tmp/moved/share/vantage/scenarios/paper_fig6_hallway.yaml"
}

check install "cmake --install into a prefix, moved to another folder" install_and_move
check version "moved bin/vantage --version" version
check simulate "moved bin/vantage simulate --duration 1 --no-video" simulate
check consumer "find_package(vantage) from the moved prefix: vantage::placement, vantage::loop" consumer

echo "install: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
