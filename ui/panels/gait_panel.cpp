// Gait settings (phases, keyframes, symmetry, regularizer, iterations).
#include <imgui.h>

#include "ui/field_widgets.hpp"
#include "ui/panels/panels.hpp"
#include "ui/widgets.hpp"

namespace sinew::ui {

void ShowGaitPanel(bool* open, Document& doc, const Selection& selection, Probe& probe, Log& log) {
  if (!begin_panel("Gait", open, 355, 240, 350, 440, true)) return end_panel();
  GaitSettings g = selected_gait(doc, selection);
  ImGui::Text("gait '%s'", g.name.c_str());
  bool changed = false;
  for (const char* key : {"prep_steps", "cycle_steps", "keyframes"}) changed |= edit_field(g, key);
  const double dt = doc.spec().simulation.time_step;
  ImGui::TextDisabled("%d steps of %.0f ms = %.2f s", g.timing.total_steps(), dt * 1e3, g.timing.total_steps() * dt);
  for (const char* key : {"symmetric", "control", "com_weight", "com_offset", "com_height_weight", "heading_weight",
                          "slack_weight", "slack_epsilon", "initial_value", "max_tension"})
    changed |= edit_field(g, key);
  changed |= edit_field(g, "iterations");
  probe.item("gait.iterations");
  changed |= edit_field(g, "search_seed");
  changed |= edit_field(g, "search_generations");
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
