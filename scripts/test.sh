#!/usr/bin/env bash
# Sets up, builds and runs the whole test suite (ctest).
#   scripts/test.sh              Release build in build/
#   scripts/test.sh --sanitize   ASan + UBSan build in build-asan/
#   scripts/test.sh --thread     ThreadSanitizer build in build-tsan/: the threaded tests only
#                                (the optimization job with concurrent edits, the motor session)
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/check_includes.sh

build=build
flags=(-DCMAKE_BUILD_TYPE=Release)
if [ "${1:-}" = "--sanitize" ]; then
  build=build-asan
  flags=(-DCMAKE_BUILD_TYPE=RelWithDebInfo -DSINEW_SANITIZE=ON)
  export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
  export LSAN_OPTIONS=suppressions=$PWD/tests/sanitizers/lsan.supp
  export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
fi
jobs=$(nproc 2>/dev/null || echo 2)
if [ "${1:-}" = "--thread" ]; then
  # libgomp (CHOLMOD's OpenMP) is not instrumented: tests/sanitizers/tsan.supp says why
  export TSAN_OPTIONS="suppressions=$PWD/tests/sanitizers/tsan.supp halt_on_error=1"
  cmake -S . -B build-tsan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSINEW_SANITIZE_THREAD=ON
  cmake --build build-tsan -j"$jobs" --target test_ui_document test_physics test_motors
  ctest --test-dir build-tsan --output-on-failure -j"$jobs" -R 'ConcurrentEdit|OptimizationJob|MotorSession|Playback'
  exit 0
fi
cmake -S . -B "$build" "${flags[@]}"
cmake --build "$build" -j"$jobs"
ctest --test-dir "$build" --output-on-failure -j"$jobs"

# a short run of every fuzz target (libFuzzer, clang; setup.sh installs clang and its runtime)
if [ "$build" = build ] && command -v clang++ > /dev/null &&
  compgen -G "/usr/lib/llvm-*/lib/clang/*/lib/linux/libclang_rt.fuzzer-x86_64.a" > /dev/null; then
  bash fuzz/run.sh "${SINEW_FUZZ_SECONDS:-15}"
fi
