#!/usr/bin/env bash
# Quick start, command 1: set up, build, and run the main job on the bundled default: the closed
# loop (`vantage simulate`) on the paper's hallway (Fig. 6), outputs in out/simulate/.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="$("$root/scripts/setup.sh" release)"
mkdir -p "$root/out"
exec "$build/bin/vantage" simulate --out "$root/out/simulate" "$@"
