#!/usr/bin/env bash
# The editor's frame time while an optimization runs (issue 4's figure): opens the
# Puppy at 1280x800 under its own Xvfb, starts the optimization (F5), watches it for
# WATCH seconds hands off, then orbits the camera (a left-button drag in circles over
# the viewport) for ORBIT seconds, quits, and prints the editor's frame statistics:
#   frame     the time to make a frame (events to presented), every frame drawn
#   interval  start to start of frames drawn back to back (while the user interacts)
#   phases    ui (ImGui frame), scene (viewport geometry and draw calls), imgui_gl, swap
#   optimizer_iteration_seconds  the optimizer's own timing of the iterations meanwhile
# Needs Xvfb and xdotool (scripts/setup.sh) and a built editor (build/app/sinew).
#   bench/editor_frame_time.sh [WATCH=25] [ORBIT=20] [BUILD=build]
set -euo pipefail
cd "$(dirname "$0")/.."
watch=${1:-25} orbit=${2:-20} build=${3:-build}
exe="$build/app/sinew"
[ -x "$exe" ] || { echo "no editor at $exe: build it first (cmake --build $build)" >&2; exit 2; }
for d in $(seq 90 130); do [ -e "/tmp/.X$d-lock" ] || { display=":$d"; break; }; done
work=$(mktemp -d)
Xvfb "$display" -screen 0 1280x800x24 > /dev/null 2>&1 &
xvfb=$!
trap 'kill $xvfb 2> /dev/null || true; rm -rf "$work"' EXIT
sleep 1
export DISPLAY=$display
"$exe" robots/puppy.json --config-dir "$work/config" --size 1280 800 --frame-stats "$work/stats.json" > "$work/log" 2>&1 &
editor=$!
sleep 6
xdotool mousemove 640 650
# NO_OPTIMIZE=1: the same without the optimization (the drawing's own cost)
if [ -z "${NO_OPTIMIZE:-}" ]; then xdotool keydown F5 && sleep 0.2 && xdotool keyup F5; fi
sleep "$watch"
# a circle of radius 60 x 30 px around (640, 650), every 10 degrees
circle="700 650 699 655 696 660 691 665 685 669 678 672 670 675 660 678 650 679 640 680 629 679 619 678 610 675 601 672
594 669 588 665 583 660 580 655 580 650 580 644 583 639 588 635 594 630 601 627 610 624 619 621 629 620 640 620 650 620 660 621
670 624 678 627 685 630 691 635 696 639 699 644"
end=$(($(date +%s) + orbit))
xdotool mousemove 640 650 mousedown 1
while [ "$(date +%s)" -lt "$end" ]; do
  set -- $circle
  while [ $# -gt 0 ]; do xdotool mousemove "$1" "$2"; sleep 0.01; shift 2; done
done
xdotool mouseup 1
xdotool keydown ctrl keydown q && sleep 0.2 && xdotool keyup q keyup ctrl
for _ in $(seq 40); do kill -0 $editor 2> /dev/null || break; sleep 0.5; done
kill $editor 2> /dev/null || true
wait $editor || true
if [ ! -s "$work/stats.json" ]; then
  echo "the editor wrote no frame statistics; its log:" >&2
  cat "$work/log" >&2
  exit 1
fi
cat "$work/stats.json"
echo
