#!/usr/bin/env bash
# Installs the missing Debian packages, then configures and builds one build tree.
#   scripts/setup.sh [release|asan]   (default: release)
# A fast no-op for packages already present; CMake rebuilds only what changed.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
kind="${1:-release}"

mapfile -t wanted < <(grep -vE '^\s*(#|$)' "$root/scripts/packages.txt")
missing=()
for p in "${wanted[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}" >&2
  sudo_cmd=()
  [ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
  "${sudo_cmd[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
fi

case "$kind" in
  release) build="$root/build"; flags=(-DCMAKE_BUILD_TYPE=Release) ;;
  # -O1 keeps the sanitized suite fast (Eigen at -O0 is ~30x slower) and its reports exact; -g1
  # (line tables only) is all the reports need and builds and links much faster than -g; the
  # benchmarks are built (and so checked) in Release only. Clang, not GCC: with ASan and UBSan it
  # compiles our heaviest files in 60 % of GCC's time and half its memory (20.6 s against 33.1 s
  # for footage_command.cc), and the Release build already checks GCC's warnings.
  asan) build="$root/build-asan"; flags=(-DCMAKE_BUILD_TYPE=Debug "-DCMAKE_CXX_FLAGS_DEBUG=-g1 -O1"
                                         -DVANTAGE_SANITIZE=ON -DVANTAGE_BUILD_BENCHMARKS=OFF
                                         -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++) ;;
  *) echo "setup: unknown build kind '$kind' (release|asan)" >&2; exit 2 ;;
esac
# VANTAGE_WERROR=ON (the test command sets it) makes every warning an error. Unset, the build
# tree keeps what it had, so the two quick-start commands do not rebuild each other's work.
[ -n "${VANTAGE_WERROR:-}" ] && flags+=("-DVANTAGE_WERROR=${VANTAGE_WERROR}")
jobs="$(nproc)"
cmake -S "$root" -B "$build" "${flags[@]}" >&2
cmake --build "$build" -j "$jobs" >&2
echo "$build"
