// The status bar: the tool, the optimization's progress, the design's problem and the last message.
#include <imgui.h>

#include "ui/panels/panels.hpp"

namespace sinew::ui {

void ShowStatusBar(Tool tool, const Log& log, const OptimizationSnapshot& snapshot, bool optimizing,
                   const Document& doc, const std::string& design_problem, bool* show_log) {
  const ImVec2 d = ImGui::GetIO().DisplaySize;
  ImGui::SetNextWindowPos(ImVec2(0, d.y - 24));
  ImGui::SetNextWindowSize(ImVec2(d.x, 24));
  ImGui::Begin("##status", nullptr,
               ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoSavedSettings |
                   ImGuiWindowFlags_NoFocusOnAppearing | ImGuiWindowFlags_NoBringToFrontOnFocus);
  ImGui::Text("tool: %s  |", to_string(tool));
  ImGui::SameLine();
  if (optimizing) {
    ImGui::TextColored(ImVec4(0.5f, 0.9f, 1, 1), "optimizing: %s  |", snapshot.message.c_str());
    ImGui::SameLine();
  }
  if (!design_problem.empty() && doc.mesh()) {
    ImGui::TextColored(ImVec4(1, 0.75f, 0.3f, 1), "design: %s  |", design_problem.c_str());
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", design_problem.c_str());
    ImGui::SameLine();
  }
  if (log.status_is_error()) ImGui::TextColored(ImVec4(1, 0.4f, 0.35f, 1), "%s", log.status().c_str());
  else ImGui::TextUnformatted(log.status().c_str());
  // one line here: the whole message on hover, and every message in the log
  if (ImGui::IsItemHovered() && !log.status().empty()) {
    ImGui::BeginTooltip();
    ImGui::PushTextWrapPos(ImGui::GetFontSize() * 40);
    ImGui::TextUnformatted(log.status().c_str());
    ImGui::TextDisabled("click for the log");
    ImGui::PopTextWrapPos();
    ImGui::EndTooltip();
  }
  if (ImGui::IsItemClicked()) *show_log = true;
  ImGui::End();
}

}  // namespace sinew::ui
