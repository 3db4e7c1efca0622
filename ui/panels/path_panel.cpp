// Target path (what the centre of mass should follow: a line, a turn, or points
// clicked on the ground) with the incline.
#include <algorithm>
#include <string>

#include <imgui.h>

#include "ui/field_widgets.hpp"
#include "ui/panels/panels.hpp"
#include "ui/widgets.hpp"

namespace sinew::ui {

void ShowPathPanel(bool* open, Document& doc, Selection& selection, Tool& tool, Probe& probe, Log& log) {
  if (!begin_panel("Target path", open, 0, 20, 350, 215, true)) return end_panel();
  const auto& gaits = doc.gaits();
  const std::string current = selected_gait_name(doc, selection);
  if (ImGui::BeginCombo("gait", current.c_str())) {
    for (const auto& [name, g] : gaits)
      if (ImGui::Selectable(name.c_str(), name == current)) selection.gait = name;
    ImGui::EndCombo();
  }
  probe.item("path.gait");
  tip("the gait the target path, the gait settings and the optimizer work on");
  ImGui::SameLine();
  if (tipped(ImGui::SmallButton("new"), "add a gait: a copy of this one under a new name (a robot keeps several)")) {
    GaitSettings g = selected_gait(doc, selection);
    int i = 1;
    while (gaits.count(std::string("gait") + std::to_string(i))) ++i;
    g.name = std::string("gait") + std::to_string(i);
    g.initial_keyframes.clear();
    g.warm_start.clear();
    if (auto st = doc.set_gait(g, "New gait"); !st) log.add(st.error().message, true);
    selection.gait = g.name;
  }
  tip("a copy of this gait under a new name");
  GaitSettings g = selected_gait(doc, selection);
  bool changed = false;
  int kind = static_cast<int>(g.target.kind);
  static const char* kinds[] = {"straight line", "quarter-circle turn", "clicked points"};
  if (tipped(ImGui::Combo("path", &kind, kinds, 3), "the target path of the centre of mass: a straight line, a quarter turn, or points drawn on the ground")) {
    g.target.kind = static_cast<TargetPath::Kind>(kind);
    if (g.target.kind == TargetPath::Kind::kPolyline && g.target.polyline.size() < 2)
      g.target.polyline = {Eigen::Vector2d::Zero(), Eigen::Vector2d(0.05, 0.0)};
    changed = true;
  }
  probe.item("path.kind");
  // the target's fields of its kind, from the gait's field list (spec/gait_spec.hpp)
  for (const char* path : {"target.speed", "target.heading_deg", "target.radius", "target.turn"}) changed |= edit_field(g, path);
  if (g.target.kind == TargetPath::Kind::kPolyline) {
    ImGui::Text("%d points after the start", std::max(0, static_cast<int>(g.target.polyline.size()) - 1));
    ImGui::SameLine();
    if (tipped(ImGui::SmallButton("restart"), "start the drawn path again: one short segment straight ahead of the rest centre of mass")) {
      g.target.polyline = {Eigen::Vector2d::Zero(), Eigen::Vector2d(0.05, 0.0)};
      changed = true;
    }
    tip("back to a 5 cm straight path; then click points on the ground (P)");
  }
  if (ImGui::RadioButton("draw on the ground (P)", tool == Tool::kDrawPath)) tool = tool == Tool::kDrawPath ? Tool::kNavigate : Tool::kDrawPath;
  probe.item("path.draw");
  tip("click points on the ground: the COM should walk through them in order at the speed above");
  changed |= edit_field(g, "incline_deg");
  if (changed)
    if (auto st = doc.set_gait(g, "Target path"); !st) log.add(st.error().message, true);
  end_panel();
}

}  // namespace sinew::ui
