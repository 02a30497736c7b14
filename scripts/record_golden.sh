#!/usr/bin/env bash
# Re-records tests/data/golden/ (tests/loop/golden_test.cc) with the built binary, for a change
# that means to change the loop's behaviour. Say in the commit what changed and why.
#   scripts/record_golden.sh [BUILD_DIR]   (default build/)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bin="${1:-$root/build}/bin/vantage"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
record() {  # scenario policy mode
  local folder="$root/tests/data/golden/${1}_${2}_${3}" flags=(--policy "$2")
  [ "$3" = oracle ] && flags+=(--oracle)
  "$bin" simulate "$root/data/scenarios/$1.yaml" "${flags[@]}" --duration 6 --no-video \
    --no-plots --out "$tmp/run" > /dev/null
  mkdir -p "$folder"
  cp "$tmp/run/timeline.csv" "$tmp/run/events.csv" "$folder/"
  echo "recorded $folder"
}
for s in paper_fig6_hallway paper_fig4 obstacles_four_targets; do
  record "$s" paper vision
  record "$s" paper oracle
done
record paper_fig6_hallway balanced vision
