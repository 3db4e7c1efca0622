// Help: from a surface mesh to a walking robot, the camera and undo.
#include <imgui.h>

#include "ui/panels/panels.hpp"
#include "ui/widgets.hpp"

namespace sinew::ui {

void ShowHelpWindow(bool* open) {
  if (!begin_panel("Help", open, 360, 60, 520, 420)) return end_panel();
  ImGui::TextWrapped(
      "From a surface mesh to a walking robot:\n"
      "1. File > Import body mesh (or drop a file): check the report, then Tetrahedralize in the Body panel.\n"
      "2. Material: stiffness, Poisson ratio, density; the motor assembly's mass and the nodes that carry it "
      "(a band below the top, or box-select with B).\n"
      "3. Cables: New cable, then click points on the body (tool C). Drag a point to move it along the surface, "
      "Delete removes the selected one. Assign cables to motors in the Motors panel.\n"
      "4. Target path: a line, a turn, or click points on the ground (tool P).\n"
      "5. Optimize: Start (F5). The motion, its COM path and the controls update every iteration.\n"
      "6. Playback: scrub, play (Space), export.\n\n"
      "Camera: right drag orbits, middle drag or Shift + right drag pans, the wheel zooms, F frames the robot.\n"
      "Ctrl+Z / Ctrl+Y undo and redo every design edit. Unsaved work is autosaved and offered back after a crash.");
  end_panel();
}

}  // namespace sinew::ui
