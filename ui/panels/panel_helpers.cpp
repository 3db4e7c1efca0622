// Helpers several panels use: the design's folder, the selected gait, wrapped coloured text.
#include "ui/panels/panel_helpers.hpp"

#include <filesystem>
#include <string>

#include <imgui.h>

#include "ui/panels/panels.hpp"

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

void wrapped_colored(const ImVec4& color, const std::string& text) {
  ImGui::PushStyleColor(ImGuiCol_Text, color);
  ImGui::TextWrapped("%s", text.c_str());
  ImGui::PopStyleColor();
}

}  // namespace sinew::ui
