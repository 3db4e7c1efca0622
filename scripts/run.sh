#!/usr/bin/env bash
# Sets up, builds and runs Sinew's main job: the editor on the Puppy where there is a
# display ($DISPLAY set), else the headless demo: the Puppy walking with its optimized gait
# (robots/puppy_walk_result.json, from `sinew --headless optimize robots/puppy.json --gait walk`),
# its trajectory written to out/puppy_trajectory.json and a ParaView animation to
# out/puppy_vtu/motion.pvd. SINEW_HEADLESS=1 forces the demo.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
jobs=$(nproc 2>/dev/null || echo 2)
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$jobs" --target sinew
if [ -n "${DISPLAY:-}" ] && [ -z "${SINEW_HEADLESS:-}" ]; then
  exec ./build/app/sinew robots/puppy.json
fi
mkdir -p out
./build/app/sinew --headless simulate robots/puppy.json --controls robots/puppy_walk_result.json \
  --out out/puppy_trajectory.json --vtu out/puppy_vtu
echo "Wrote out/puppy_trajectory.json and out/puppy_vtu/motion.pvd (open it in ParaView)."
