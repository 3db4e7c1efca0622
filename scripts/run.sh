#!/usr/bin/env bash
# Sets up, builds and runs Sinew's main job: the editor on the Puppy where a
# display exists and the editor is built, otherwise the headless demo that
# simulates the Puppy and writes its trajectory (and a ParaView animation).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
jobs=$(nproc 2>/dev/null || echo 2)
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$jobs" --target sinew

if [ -n "${DISPLAY:-}" ] && ./build/app/sinew --has-editor >/dev/null 2>&1; then
  exec ./build/app/sinew robots/puppy.json
fi
mkdir -p out
echo "No display (or no editor in this build): running the headless Puppy demo."
./build/app/sinew --headless simulate robots/puppy.json --controls robots/puppy_demo_controls.csv \
  --out out/puppy_trajectory.json --vtu out/puppy_vtu
echo "Wrote out/puppy_trajectory.json and out/puppy_vtu/motion.pvd (open it in ParaView)."
