#!/usr/bin/env bash
# Builds cspz and runs every test. Installs missing Debian packages first.
#   scripts/test.sh              release build in build/release
#   scripts/test.sh --sanitize   AddressSanitizer + UndefinedBehaviorSanitizer build in build/asan
#   scripts/test.sh --tsan       ThreadSanitizer build in build/tsan of the tests that run threads:
#                                the block cache's and the reader's, the sampler's, the
#                                compression pipeline's, the mask encoder's and the OMPL planners'
set -euo pipefail
cd "$(dirname "$0")/.."
"$(pwd)/scripts/install-deps.sh"

build=build/release
# The release build holds the Python module and its tests (tests/python); the sanitizer builds
# leave it out (python3 would need their runtimes preloaded).
source scripts/release-flags.sh
flags=("${release_flags[@]}")
targets=()
tests=()
case "${1:-}" in
  --sanitize)
    build=build/asan
    # Line tables are all a sanitizer's report needs (-g1: the build is a third faster than with
    # -g); the benchmarks, which no test runs, are left out.
    # Built with clang (scripts/install-deps.sh installs clang-14): about 30% less CPU than GCC
    # for this build, and its UBSan reports an out-of-range enum load that GCC's did not. The
    # system libraries (gtest, OMPL, FCL) are GCC's: the same libstdc++ ABI.
    flags=(-DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14
           -DCMAKE_BUILD_TYPE=Debug -DCSPZ_SANITIZE=ON -DCSPZ_BUILD_PYTHON=OFF -DCSPZ_BUILD_BENCH=OFF
           -DCMAKE_CXX_FLAGS_DEBUG=-g1 -DCMAKE_C_FLAGS_DEBUG=-g1)
    export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
    export CSPZ_TEST_SCALE=small
    ;;
  --tsan)
    build=build/tsan
    # Without function entry/exit hooks: GCC instruments the resolvers of target_clones functions
    # (src/codec/dct.cpp), which run before the TSan runtime is up and crash there. Races are
    # still caught; their reports show the racing accesses' frames only.
    tsan="-fsanitize=thread --param=tsan-instrument-func-entry-exit=0"
    flags=("${release_flags[@]}" "-DCMAKE_CXX_FLAGS=$tsan" "-DCMAKE_C_FLAGS=$tsan"
           -DCMAKE_EXE_LINKER_FLAGS=-fsanitize=thread -DCSPZ_BUILD_PYTHON=OFF)
    export TSAN_OPTIONS=halt_on_error=1:second_deadlock_stack=1
    export CSPZ_TEST_SCALE=small
    targets=(--target reader_block_cache_test reader_test reader_dct_test reader_resident_mask_test sampler_test codec_compress_test
             codec_tt_test mask_test planner_ompl_test)
    # The tests that run threads: the reader's, the sampler's, the compressor's, the tt encoder's
    # and the mask encoder's worker threads, and OMPL's (PRM* grows its roadmap in a thread of its own beside the one that checks for a
    # solution, both asking the space).
    tests=(-R 'EightThreads|Sampler[.]|Compress[.](OneAndTwoThreads|Streaming)|TtCodec[.]Threads|MaskTiled[.]Threads|EveryPlanner')
    ;;
  "") ;;
  *)
    echo "usage: scripts/test.sh [--sanitize | --tsan]" >&2
    exit 2
    ;;
esac
jobs=$(nproc)
cmake -S . -B "$build" -G Ninja "${flags[@]}" >/dev/null
cmake --build "$build" -j "$jobs" "${targets[@]}"
ctest --test-dir "$build" --output-on-failure -j "$jobs" "${tests[@]}"
