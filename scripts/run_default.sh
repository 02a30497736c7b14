#!/usr/bin/env bash
# Quick start, command 1: set up, build, and run the main job on the bundled default.
# Today that is the paper's Fig. 2 placement case (target at the origin facing +y,
# d_opt = 2 m, sigma = 0.4 m) with its heatmap written to out/fig2_heatmap.png.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="$("$root/scripts/setup.sh" release)"
mkdir -p "$root/out"
exec "$build/src/apps/vantage" placement --target 0,0,1.5707963267948966 --d-opt 2 --sigma 0.4 \
  --bounds -4,-4,4,4 --heatmap "$root/out/fig2_heatmap.png" "$@"
