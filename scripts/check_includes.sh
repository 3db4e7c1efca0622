#!/usr/bin/env bash
# Fails when an engine file includes a module that comes after its own in the order data
# flows (README, docs/design.md): a module may include only itself and the ones before it.
set -euo pipefail
cd "$(dirname "$0")/.."
order=(common mesh spec model energy sim control diff opt calib io job sweep motors)
declare -A rank
for i in "${!order[@]}"; do rank[${order[$i]}]=$i; done
bad=0
for dir in "${order[@]}"; do
  for file in engine/"$dir"/*.hpp engine/"$dir"/*.cpp; do
    [ -e "$file" ] || continue
    while IFS= read -r line; do
      inc=${line#*\"}
      inc=${inc%%\"*}
      mod=${inc%%/*}
      [ -n "${rank[$mod]+x}" ] || continue
      if [ "${rank[$mod]}" -gt "${rank[$dir]}" ]; then
        echo "$file includes $inc: $dir comes before $mod in the order data flows (${order[*]})"
        bad=1
      fi
    done < <(grep -E '^\s*#\s*include\s+"' "$file" || true)
  done
done
# the engine never includes the editor
if grep -rlE '^\s*#\s*include\s+"ui/' engine > /dev/null; then
  grep -rnE '^\s*#\s*include\s+"ui/' engine
  bad=1
fi
if [ "$bad" -ne 0 ]; then
  echo "check_includes: includes run against the flow (see above); move the shared piece down into the earlier module"
  exit 1
fi
echo "check_includes: every engine include follows the order ${order[*]}"
