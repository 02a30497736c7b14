#!/usr/bin/env bash
# Draws the module graph, docs/images/modules.png: vantage's own targets and their link edges
# (solid: PUBLIC, dotted: PRIVATE), from a configured build tree.
#   scripts/module_graph.sh [--all-edges] BUILD_DIR
# The picture leaves out every edge A -> C that a longer path A -> B -> C implies (tred), so the
# layers show; --all-edges draws every direct link instead.
# A configured tree is enough (nothing is built), e.g.
#   cmake -S . -B build-graph -DVANTAGE_BUILD_BENCHMARKS=OFF && scripts/module_graph.sh build-graph
# Needs dot and tred (Debian package graphviz, in scripts/packages.txt). The options (which targets, the
# layout) are cmake/CMakeGraphVizOptions.cmake, copied to BUILD_DIR/ where cmake reads them; the
# graph files go to BUILD_DIR/module-graph/.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
all_edges=0
if [ "${1:-}" = "--all-edges" ]; then
  all_edges=1
  shift
fi
if [ $# -ne 1 ]; then
  echo "usage: $0 [--all-edges] BUILD_DIR" >&2
  exit 2
fi
build="$(cd "$1" && pwd)"
if [ ! -f "$build/CMakeCache.txt" ]; then
  echo "module_graph: $build is not a configured build tree (run cmake -S $root -B $build)" >&2
  exit 2
fi
if ! command -v dot >/dev/null || ! command -v tred >/dev/null; then
  echo "module_graph: needs dot and tred: apt-get install graphviz (scripts/packages.txt)" >&2
  exit 2
fi

cp "$root/cmake/CMakeGraphVizOptions.cmake" "$build/CMakeGraphVizOptions.cmake"
out="$build/module-graph"
rm -rf "$out"
mkdir -p "$out"
if ! cmake --graphviz="$out/modules.dot" "$build" >"$out/cmake.log" 2>&1; then
  cat "$out/cmake.log" >&2
  echo "module_graph: cmake --graphviz failed" >&2
  exit 1
fi

# CMake's own legend (every kind of target) goes; the labels lose the vantage_ prefix and the
# alias line ("vantage_io\n(vantage::io)" -> "io"); the CLI's two targets are marked as apps.
awk '/^subgraph clusterLegend \{/ { skip = 1; next }
     skip && /^\}/ { skip = 0; next }
     !skip' "$out/modules.dot" |
  sed -E \
    -e 's/label = "vantage_([a-z0-9_]+)\\n\(vantage::[a-z0-9_]+\)", shape = [a-z]+/label = "\1", shape = box, style = "rounded"/' \
    -e 's/label = "vantage_cli", shape = [a-z]+/label = "apps\\nvantage_cli", shape = box, style = "rounded,filled", fillcolor = "#e8e8e8"/' \
    -e 's/label = "vantage", shape = [a-z]+/label = "apps\\nvantage (executable)", shape = box, style = "rounded,filled", fillcolor = "#e8e8e8"/' \
    >"$out/modules.clean.dot"
if ((all_edges)); then
  caption="A -> B: A links B (solid: PUBLIC, dotted: PRIVATE)"
  cp "$out/modules.clean.dot" "$out/modules.drawn.dot"
else
  caption="A -> B: A links B (solid: PUBLIC, dotted: PRIVATE)\nlinks implied by a longer path are not drawn"
  tred "$out/modules.clean.dot" >"$out/modules.drawn.dot"
fi

mkdir -p "$root/docs/images"
dot -Tpng -Gdpi=110 -Glabel="$caption" -Glabelloc=b -Gfontsize=12 \
  -o "$root/docs/images/modules.png" "$out/modules.drawn.dot"
echo "$root/docs/images/modules.png"
