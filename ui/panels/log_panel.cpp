// The log: every message in full, errors in red.
#include <imgui.h>

#include "ui/panels/panels.hpp"
#include "ui/widgets.hpp"

namespace sinew::ui {

void ShowLogPanel(bool* open, Log& log) {
  if (!begin_panel("Log", open, 340, 560, 600, 200)) return end_panel();
  if (tipped(ImGui::Button("Clear"), "empty the log")) log.clear();
  ImGui::BeginChild("log");
  for (const auto& [m, err] : log.lines()) {
    if (err) ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1, 0.45f, 0.4f, 1));
    ImGui::TextWrapped("%s", m.c_str());  // in full, wrapped
    if (err) ImGui::PopStyleColor();
  }
  if (ImGui::GetScrollY() >= ImGui::GetScrollMaxY()) ImGui::SetScrollHereY(1.0f);
  ImGui::EndChild();
  end_panel();
}

}  // namespace sinew::ui
