// Markers: place them by clicking the body (tool M), rename and delete them (undoable,
// like cables).
#include <string>

#include <imgui.h>
#include <imgui_stdlib.h>

#include "ui/panels/panel_helpers.hpp"
#include "ui/panels/panels.hpp"
#include "ui/widgets.hpp"

namespace sinew::ui {

void ShowMarkersPanel(bool* open, Document& doc, Selection& selection, Tool& tool, const Tracking& tracking,
                      Probe& probe) {
  if (!begin_panel("Markers", open, 340, 540, 330, 230)) return end_panel();
  const RobotSpec& spec = doc.spec();
  const int n = static_cast<int>(spec.markers.size());
  if (selection.marker >= n) selection.marker = -1;
  ImGui::BeginDisabled(!doc.mesh());
  if (ImGui::RadioButton("place on the body (M)", tool == Tool::kPlaceMarker))
    tool = tool == Tool::kPlaceMarker ? Tool::kNavigate : Tool::kPlaceMarker;
  probe.item("markers.place");
  tip("click on the body to put a motion-capture marker there (a click on a marker selects it); "
      "name them as the tracking system does");
  ImGui::EndDisabled();
  ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyleColorVec4(ImGuiCol_TextDisabled));
  ImGui::TextWrapped("%d marker%s, bound to the surface when the design compiles", n, n == 1 ? "" : "s");
  ImGui::PopStyleColor();
  if (!tracking.mismatch.empty()) wrapped_colored(kWarn, tracking.mismatch);
  for (int i = 0; i < n; ++i) {
    ImGui::PushID(i);
    const MarkerSpec& mk = spec.markers[i];
    const bool seen = tracking.data && tracking.data->marker_index(mk.name) >= 0;
    if (ImGui::Selectable("##sel", selection.marker == i, 0, ImVec2(12, 0))) selection.marker = i;
    tip("select this marker (shown larger in the viewport)");
    ImGui::SameLine();
    std::string name = mk.name;
    ImGui::SetNextItemWidth(110);
    if (ImGui::InputText("##name", &name) && !name.empty()) {
      doc.edit("Rename marker", [&](RobotSpec& s) { s.markers[i].name = name; });
      selection.marker = i;
    }
    probe.item(std::string("markers.name") + std::to_string(i));
    tip("the marker's name: the tracking file's column for it");
    ImGui::SameLine();
    ImGui::TextDisabled("%.0f, %.0f, %.0f mm", mk.position[0] * 1e3, mk.position[1] * 1e3, mk.position[2] * 1e3);
    if (tracking.data) {
      ImGui::SameLine();
      ImGui::TextColored(seen ? kGood : kWarn, seen ? "tracked" : "not tracked");
    }
    ImGui::SameLine();
    if (tipped(ImGui::SmallButton("x"), "delete this marker (Ctrl+Z undoes)")) {
      doc.edit("Delete marker", [&](RobotSpec& s) { s.markers.erase(s.markers.begin() + i); }, 0);
      selection.marker = -1;
      ImGui::PopID();
      break;
    }
    probe.item(std::string("markers.delete") + std::to_string(i));
    ImGui::PopID();
  }
  end_panel();
}

}  // namespace sinew::ui
