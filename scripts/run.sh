#!/usr/bin/env bash
# Sets up, builds and runs Sinew's main job. Until the editor lands this is the
# headless demo: the Puppy walking with its optimized gait (robots/puppy_walk_result.json, from
# `sinew --headless optimize robots/puppy.json --gait walk`), its trajectory written to
# out/puppy_trajectory.json and a ParaView animation to out/puppy_vtu/motion.pvd.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
jobs=$(nproc 2>/dev/null || echo 2)
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$jobs" --target sinew
mkdir -p out
./build/app/sinew --headless simulate robots/puppy.json --controls robots/puppy_walk_result.json \
  --out out/puppy_trajectory.json --vtu out/puppy_vtu
echo "Wrote out/puppy_trajectory.json and out/puppy_vtu/motion.pvd (open it in ParaView)."
