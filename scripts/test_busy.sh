#!/usr/bin/env bash
# Runs the editor's GUI scenarios (or any ctest selection) with two other busy processes on
# the machine, as a user's CI runner or a laptop compiling something else would be (issue 28,
# item 2): the tests' waits follow progress, not a clock, so they must pass like this.
#   scripts/test_busy.sh                 ctest -L gui in build/, with 2 busy processes
#   scripts/test_busy.sh -R Stand        any ctest arguments instead of -L gui
# Prints the load seen while the tests ran; exits with ctest's status.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${SINEW_BUILD:-build}
[ -x "$build/tests/test_ui" ] || { echo "build $build first (scripts/test.sh)"; exit 2; }
busy=()
for _ in 1 2; do
  sh -c 'while :; do :; done' &
  busy+=($!)
done
trap 'kill "${busy[@]}" 2>/dev/null || true' EXIT
args=("$@")
[ ${#args[@]} -gt 0 ] || args=(-L gui)
start=$(date +%s)
status=0
ctest --test-dir "$build" --output-on-failure "${args[@]}" || status=$?
echo "test_busy: ctest ${args[*]} with 2 busy processes: status $status in $(( $(date +%s) - start )) s, load $(cut -d' ' -f1-3 /proc/loadavg)"
exit $status
