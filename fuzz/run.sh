#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (build-fuzz/, -DSINEW_FUZZ=ON) and runs each.
#   fuzz/run.sh                 20 s per target (what CI runs)
#   fuzz/run.sh 600             ten minutes per target
#   RUNS=1000000 fuzz/run.sh    a fixed number of inputs per target instead of a time
#   TARGETS="surface" fuzz/run.sh   only these targets
#   FORK_JOBS=2 fuzz/run.sh     mesh_import on two cores (it always fuzzes in fork mode)
# Seeds come from fuzz/corpus/<target>/ and are never modified: new inputs go to a
# temporary folder. A crash fails the run, except a crash whose stack is inside
# libassimp: assimp is not our code; the importer guards it (it runs in a child
# process), and such crashes are listed for reporting upstream.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-20}
build=build-fuzz
export CCACHE_BASEDIR=${CCACHE_BASEDIR:-$PWD}
launcher=()
if command -v ccache > /dev/null; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
cxx=$(command -v clang++ || command -v clang++-14)
cc=$(command -v clang || command -v clang-14)
cmake -S . -B "$build" -DSINEW_FUZZ=ON -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER="$cxx" \
  -DCMAKE_C_COMPILER="$cc" "${launcher[@]}" > /dev/null
cmake --build "$build" -j"$(nproc 2>/dev/null || echo 2)" --target fuzzers

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export ASAN_OPTIONS=detect_leaks=0:allocator_may_return_null=1
failed=0
for target in ${TARGETS:-robot mesh_import surface medit controls}; do
  bin="$build/fuzz/fuzz_$target"
  mkdir -p "$work/$target" "$work/artifacts_$target"
  limit=(-max_total_time="$seconds")
  if [ -n "${RUNS:-}" ]; then limit=(-runs="$RUNS"); fi
  mode=()
  # assimp aborts on some inputs: fork mode keeps fuzzing past them, they are judged below
  if [ "$target" = mesh_import ]; then mode=(-fork="${FORK_JOBS:-1}" -ignore_crashes=1 -ignore_timeouts=1 -ignore_ooms=1); fi
  log="$work/$target.log"
  set +e
  # mesh_import: assimp hangs on some PLY headers; a short timeout keeps the workers fuzzing
  timeout=10
  if [ "$target" = mesh_import ]; then timeout=2; fi
  "$bin" "${limit[@]}" "${mode[@]}" -timeout="$timeout" -rss_limit_mb=2048 -print_final_stats=1 \
    -artifact_prefix="$work/artifacts_$target/" "$work/$target" "fuzz/corpus/$target" > "$log" 2>&1
  rc=$?
  set -e
  runs=$( (grep -E '^stat::number_of_executed_units' "$log" || true) | tail -1 | awk '{print $2}')
  # fork mode prints no final stats: its last "#N:" line counts the inputs
  if [ -z "$runs" ]; then runs=$( (grep -oE '^#[0-9]+' "$log" || true) | tail -1 | tr -d '#'); fi
  ours=0 theirs=0
  for crash in "$work/artifacts_$target"/crash-* "$work/artifacts_$target"/timeout-* "$work/artifacts_$target"/oom-*; do
    [ -e "$crash" ] || continue
    # mesh_import fuzzes with -ignore_timeouts/-ignore_ooms: a slow input is the isolated
    # import's time cap at work, not a crash; re-running it would only wait for that cap
    if [ "$target" = mesh_import ] && [[ "$(basename "$crash")" != crash-* ]]; then
      echo "  slow input (ignored: the isolated import's time cap bounds it): $(basename "$crash")"
      continue
    fi
    # the first frame of the stack that is not the sanitizer, libFuzzer or libc
    frame=$(timeout 300 "$bin" -timeout=60 "$crash" 2>&1 | grep -E '^ +#[0-9]+ ' |
      grep -vE 'sanitizer|libFuzzer|fuzzer::|libc\.so|raise|abort|pthread_kill|__assert| in operator new| in operator delete| in (malloc|calloc|realloc) ' | head -1 || true)
    if echo "$frame" | grep -q 'libassimp'; then
      theirs=$((theirs + 1))
      echo "  assimp crash (guarded by the isolated import): $(basename "$crash")"
    else
      ours=$((ours + 1))
      echo "  CRASH in Sinew code: $(basename "$crash"): $frame"
      cp "$crash" "fuzz/crash-$target-$(basename "$crash")" || true
    fi
  done
  if [ "$target" != mesh_import ] && [ "$rc" -ne 0 ] && [ "$ours" -eq 0 ]; then
    ours=1
    tail -30 "$log"
  fi
  printf 'fuzz %-12s %10s inputs, %d crashes in our code, %d inside assimp\n' "$target" "${runs:-?}" "$ours" "$theirs"
  if [ "$ours" -ne 0 ]; then failed=1; fi
done
exit $failed
