#!/usr/bin/env bash
# Fuzzes every parser of user files: builds the libFuzzer harnesses of fuzz/ with Clang, ASan and
# UBSan in build-fuzz/, then runs each for FUZZ_SECONDS (default 20) from a seed corpus of the
# bundled files, two at a time. FUZZ_SEED fixes libFuzzer's random seed (default 0: a new one each
# run), so that a CI run repeats what the same commit did before. Fails on a crash, a leak, a timeout (10 s per input), more than
# 2 GB, or any exception but InputError; the input that did it is left in
# build-fuzz/artifacts/ for a regression test.
#   scripts/fuzz.sh
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="$root/build-fuzz"
seconds="${FUZZ_SECONDS:-20}"
fuzz_seed="${FUZZ_SEED:-0}"
flags=(-DCMAKE_BUILD_TYPE=Debug "-DCMAKE_CXX_FLAGS_DEBUG=-g1 -O1" -DVANTAGE_FUZZ=ON
       -DVANTAGE_BUILD_BENCHMARKS=OFF)
[ -n "${VANTAGE_WERROR:-}" ] && flags+=("-DVANTAGE_WERROR=${VANTAGE_WERROR}")
CC=clang CXX=clang++ cmake -S "$root" -B "$build" "${flags[@]}" > /dev/null
harnesses=(scenario_fuzz bundle_fuzz calibration_xml_fuzz calibration_yaml_fuzz schedule_fuzz
           batch_fuzz image_pattern_fuzz rosbag_mcap_fuzz ros_messages_fuzz)
cmake --build "$build" -j "$(nproc)" --target "${harnesses[@]}" > /dev/null

# Seeds: the bundled files of each format (copied: libFuzzer adds what it finds to its corpus).
corpus="$(mktemp -d)"
trap 'rm -rf "$corpus"' EXIT
seed() {  # harness files...
  mkdir -p "$corpus/$1"
  local name="$1"
  shift
  cp "$@" "$corpus/$name/"
}
seed scenario_fuzz "$root"/data/scenarios/*.yaml "$root"/data/scenarios/suite/[a-r]*.yaml
seed bundle_fuzz "$root"/data/bundles/*.yaml
seed calibration_xml_fuzz "$root"/tests/data/calibration/*.xml
seed calibration_yaml_fuzz "$root"/tests/data/calibration/*.yaml
seed schedule_fuzz "$root"/data/schedule/*.json
seed batch_fuzz "$root"/data/scenarios/suite/suite.yaml
seed rosbag_mcap_fuzz "$root"/tests/data/rosbag2/talker_mcap/talker.mcap
seed ros_messages_fuzz "$root"/tests/data/cdr/*.cdr
mkdir -p "$corpus/image_pattern_fuzz"
for p in 'img_%04d.png' 'frames/%d.jpg' '100%%_%3d.png' 'a%%b'; do
  printf '%s' "$p" > "$corpus/image_pattern_fuzz/$(printf '%s' "$p" | md5sum | cut -c1-8)"
done

mkdir -p "$build/artifacts"
run() {  # harness
  local log="$build/artifacts/$1.log"
  if ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
      "$build/fuzz/$1" -max_total_time="$seconds" -seed="$fuzz_seed" -timeout=10 -rss_limit_mb=2048 \
      -max_len=65536 -artifact_prefix="$build/artifacts/$1-" "$corpus/$1" > "$log" 2>&1; then
    echo "fuzz: $1 $(grep -E '^Done|stat::number_of_executed_units' "$log" | tail -1)"
  else
    echo "fuzz: $1 FAILED (log $log)" >&2
    tail -40 "$log" >&2
    return 1
  fi
}
export -f run
export build seconds fuzz_seed corpus
printf '%s\n' "${harnesses[@]}" | xargs -P "$(nproc)" -I{} bash -c 'run {}'
