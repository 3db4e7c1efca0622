// Target path (what the centre of mass should follow: a line, a turn, or points
// clicked on the ground) with the incline; gait settings (phases, keyframes,
// symmetry, regularizer, iterations).
#include <cmath>
#include <string>

#include <filesystem>

#include <imgui.h>
#include <imgui_stdlib.h>

#include "ui/panels/panels.hpp"
#include "ui/widgets.hpp"

namespace sinew::ui {

std::string design_folder(const Document& doc) {
  return doc.path().empty() ? std::string() : std::filesystem::path(doc.path()).parent_path().string();
}

std::string selected_gait_name(const Document& doc, const Selection& selection) {
  const auto& gaits = doc.gaits();
  if (gaits.empty() || gaits.count(selection.gait)) return selection.gait;
  return gaits.count("walk") ? "walk" : gaits.begin()->first;
}

GaitSettings selected_gait(const Document& doc, const Selection& selection) {
  const auto& gaits = doc.gaits();
  const std::string name = selected_gait_name(doc, selection);
  if (auto it = gaits.find(name); it != gaits.end()) return it->second;
  GaitSettings g;
  g.name = name;
  return g;
}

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
  changed |= edit_number("speed [mm/s]", g.target.speed, 1e3, 0.0, 200.0, "%.1f", "how fast the target moves along the path during the cycles");
  if (g.target.kind == TargetPath::Kind::kLine) {
    changed |= edit_number("heading [deg]", g.target.heading_deg, 1.0, -180.0, 180.0, "%.0f", "direction on the ground: 0 is +x (forward), 90 is +z (left)");
  } else if (g.target.kind == TargetPath::Kind::kArc) {
    changed |= edit_number("radius [cm]", g.target.radius, 100.0, 1.0, 200.0, "%.1f", "of the turn, starting along +x");
    changed |= tipped(ImGui::Checkbox("turn left", &g.target.turn_left), "turn to the robot's left (else to its right)");
  } else {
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
  changed |= edit_number("incline [deg]", g.incline_deg, 1.0, -45.0, 45.0, "%.1f", "ground slope rising along +x (gravity is rotated; the ground is drawn tilted)");
  if (changed)
    if (auto st = doc.set_gait(g, "Target path"); !st) log.add(st.error().message, true);
  end_panel();
}

void ShowGaitPanel(bool* open, Document& doc, const Selection& selection, Probe& probe, Log& log) {
  if (!begin_panel("Gait", open, 355, 240, 350, 440, true)) return end_panel();
  GaitSettings g = selected_gait(doc, selection);
  ImGui::Text("gait '%s'", g.name.c_str());
  bool changed = false;
  changed |= edit_int("preparatory steps", g.timing.prep_steps, 0, 1000, "steps before the cycles start (the robot gets into its gait)");
  changed |= edit_int("cycle steps", g.timing.cycle_steps, 2, 1000, "steps in one cycle; the motion is the preparatory phase and two cycles");
  changed |= edit_int("keyframes per cycle", g.timing.keyframes, 2, 64, "spline keyframes per motor and cycle: the optimizer's parameters");
  const double dt = doc.spec().simulation.time_step;
  ImGui::TextDisabled("%d steps of %.0f ms = %.2f s", g.timing.total_steps(), dt * 1e3, g.timing.total_steps() * dt);
  changed |= ImGui::Checkbox("bilateral symmetry", &g.symmetric);
  tip("mirror partners play the same signal half a period apart (fewer parameters, straighter gaits)");
  int mode = g.mode == ControlMode::kContraction ? 0 : 1;
  static const char* modes[] = {"contraction (motor position)", "tension (force)"};
  if (tipped(ImGui::Combo("control", &mode, modes, 2), "what the optimizer controls: cable contraction u [mm] (the paper), or cable tension")) {
    g.mode = mode == 0 ? ControlMode::kContraction : ControlMode::kTension;
    changed = true;
  }
  changed |= edit_number("COM weight", g.com_weight, 1.0, 0.0, 100.0, "%.3f", "weight of tracking the target path (horizontal position)");
  changed |= ImGui::Checkbox("free COM offset", &g.com_offset_free);
  tip("track the path's shape and speed wherever along it the robot stands (the mean horizontal error is "
      "not counted); off: from the rest position, as in the paper");
  changed |= edit_number("COM height weight", g.com_height_weight, 1.0, 0.0, 100.0, "%.3f", "weight of the COM's height error (0: height is free, as in the paper)");
  changed |= edit_number("heading weight", g.heading_weight, 1.0, 0.0, 100.0, "%.3f", "weight of the body's heading error against the target path's direction [per rad^2] (0: only the COM is tracked, as in the paper)");
  changed |= edit_number("slack weight", g.slack_weight, 1.0, 0.0, 10.0, "%.4f", "weight of the slack-eating regularizer (keeps cables taut)");
  changed |= edit_number("slack epsilon [mm]", g.slack_epsilon, 1e3, 0.0, 10.0, "%.2f", "the regularizer pulls cables to at least this much stretch");
  changed |= edit_number("initial value [mm]", g.initial_value, 1e3, -10.0, 50.0, "%.2f", "starting keyframe value for motors without an initial guess");
  changed |= edit_int("iterations", g.iterations, 0, 500, "Gauss-Newton iteration cap");
  probe.item("gait.iterations");
  changed |= edit_int("search seed", g.search_seed, 0, 1000000, "gait discovery's random seed (runs when there is no warm start and no initial guess)");
  changed |= edit_int("search generations", g.search_generations, 0, 100, "CMA-ES generations of gait discovery at most (0: the structured seeds only)");
  probe.item("gait.generations");
  if (!g.initial_keyframes.empty()) {
    ImGui::TextDisabled("initial guess for %d motors", static_cast<int>(g.initial_keyframes.size()));
    ImGui::SameLine();
    if (tipped(ImGui::SmallButton("clear guess"), "forget the warm-start keyframes: the next optimization starts from rest")) {
      g.initial_keyframes.clear();
      changed = true;
    }
  }
  if (changed)
    if (auto st = doc.set_gait(g, "Gait settings"); !st) log.add(st.error().message, true);
  end_panel();
}

}  // namespace sinew::ui
