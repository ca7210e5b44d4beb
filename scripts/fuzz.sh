#!/usr/bin/env bash
# Fuzzes each target of tests/fuzz (doc/fuzzing.md) for SECONDS (default 60) with libFuzzer, on
# a copy of its seed corpus, in a clang build in build/fuzz. Installs missing packages first.
#   scripts/fuzz.sh [SECONDS] [TARGET...]    TARGET: container, field_block, ... (default: all)
# Each target's run is in build/fuzz/runs/<target>/ (log, corpus, crash-* / leak-* / timeout-*
# inputs). Prints one line per target; exits 1 when any target found a crash.
set -euo pipefail
cd "$(dirname "$0")/.."
"$(pwd)/scripts/install-deps.sh" --fuzz

seconds=${1:-60}
[ $# -gt 0 ] && shift
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=($(ls tests/fuzz/corpus))
build=build/fuzz

CC=clang-14 CXX=clang++-14 cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCSPZ_FUZZ=ON >/dev/null
cmake --build "$build" -j "$(nproc)" --target "${targets[@]/#/fuzz_}"

export ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1
export LSAN_OPTIONS="suppressions=$(pwd)/tests/fuzz/lsan.supp"
found=0
for t in "${targets[@]}"; do
  run="$build/runs/$t"
  rm -rf "$run"
  mkdir -p "$run/corpus" "$run/artifacts"
  cp tests/fuzz/corpus/"$t"/* "$run/corpus/"
  # -timeout: an input slower than 10 s is a finding; -rss_limit_mb: so is one over 2 GiB.
  # libhdf5 (in the raw reader's child process) asks malloc for sizes read from a damaged file,
  # and copes when it answers null.
  asan=$ASAN_OPTIONS
  [ "$t" = hdf5 ] && asan+=:allocator_may_return_null=1:max_allocation_size_mb=2048
  ASAN_OPTIONS=$asan "$build/tests/fuzz/fuzz_$t" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
    -artifact_prefix="$run/artifacts/" "$run/corpus" >"$run/log" 2>&1 || true
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$run/log")
  artifacts=$(ls "$run/artifacts" | wc -l)
  echo "fuzz $t: ${execs:-?} executions in ${seconds} s, $artifacts findings ($run)"
  [ "$artifacts" -eq 0 ] || found=1
done
exit $found
