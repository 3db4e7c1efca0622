// Cables: create, select, route by clicking (tool C), reorder and delete their
// points, stiffness.
#include <algorithm>
#include <cstdio>
#include <string>

#include <imgui.h>
#include <imgui_stdlib.h>

#include "model/rig.hpp"
#include "ui/panels/panels.hpp"
#include "ui/widgets.hpp"

namespace sinew::ui {

void ShowCablesPanel(bool* open, PanelColumn& column, Document& doc, Selection& selection, Tool& tool, Probe& probe, Log& log) {
  // in the left column, leaving the Motors panel below at least 230 px
  if (!begin_column_panel(column, "Cables", open, std::max(110.0f, column_room(column) - 230))) return end_panel();
  const RobotSpec& spec = doc.spec();
  const int n = static_cast<int>(spec.cables.size());
  if (selection.cable >= n) selection.cable = -1;
  ImGui::BeginDisabled(!doc.mesh());
  if (tipped(ImGui::Button("New cable"), "add a cable and start routing it: click points on the body, in order along the cable")) {
    const int c = n;
    doc.edit("New cable", [&](RobotSpec& s) {
      CableSpec cable;
      cable.name = std::string("cable") + std::to_string(c);
      s.cables.push_back(cable);
    }, 0);
    selection.cable = c;
    selection.point = -1;
    tool = Tool::kRouteCable;
  }
  probe.item("cables.new");
  tip("adds a cable and starts routing it: click points on the body, in order");
  ImGui::SameLine();
  if (ImGui::RadioButton("route (C)", tool == Tool::kRouteCable)) tool = tool == Tool::kRouteCable ? Tool::kNavigate : Tool::kRouteCable;
  probe.item("cables.route");
  tip("click on the body to add a point after the selected one; drag a point to move it along the surface");
  ImGui::SameLine();
  if (ImGui::Button("Suggest cables") && doc.mesh()) {
    // the feet at rest, the legs above them, a front and a back cable on each, a motor each,
    // mirror partners where the body is left-right symmetric (model/rig.hpp); one undo step
    auto rigged = suggest_cables(doc.spec(), doc.mesh()->tets, RigOptions{});
    if (!rigged) {
      log.add("suggest cables: " + rigged.error().message, true);
    } else {
      const RobotSpec out = rigged->spec;
      doc.edit("Suggest cables", [&](RobotSpec& s) { s = out; }, 0);
      selection.cable = -1;
      selection.motor = -1;
      log.add("suggested " + std::to_string(out.cables.size()) + " cables and " + std::to_string(out.motors.size()) +
              " motors (Ctrl+Z undoes): " + rigged->summary());
    }
  }
  probe.item("cables.suggest");
  tip("find the feet and the legs above them and route a front and a back cable on each leg, a motor each,\nmirrored where the body is left-right symmetric; it replaces the design's cables and motors (Ctrl+Z undoes)");
  ImGui::EndDisabled();

  for (int c = 0; c < n; ++c) {
    const auto& cable = spec.cables[c];
    std::string driven = "undriven";
    for (const auto& m : spec.motors)
      if (std::find(m.cables.begin(), m.cables.end(), c) != m.cables.end()) driven = m.name;
    const std::string label = cable.name + std::string("  (") + std::to_string(cable.points.size()) + " points, " + driven + std::string(")##cable") + std::to_string(c);
    if (tipped(ImGui::Selectable(label.c_str(), selection.cable == c), "select this cable: its points are listed below and can be moved in the viewport")) {
      selection.cable = c;
      selection.point = -1;
    }
    probe.item(std::string("cables.item") + std::to_string(c));
  }
  if (selection.cable >= 0) {
    const int c = selection.cable;
    const auto& cable = spec.cables[c];
    section("selected cable");
    std::string name = cable.name;
    if (tipped(ImGui::InputText("name", &name), "the cable's name, used by motors and in result files")) doc.edit("Rename cable", [&](RobotSpec& s) { s.cables[c].name = name; });
    double k = cable.stiffness;
    if (edit_number("stiffness [N/m]", k, 1.0, 10.0, 1e5, "%.0f", "of the one-sided spring that models the cable (stiff: nearly inextensible)"))
      doc.edit("Cable stiffness", [&](RobotSpec& s) { s.cables[c].stiffness = k; });
    if (cable.points.size() < 2) ImGui::TextColored(ImVec4(1, 0.75f, 0.3f, 1), "a cable needs at least 2 points");
    for (int p = 0; p < static_cast<int>(cable.points.size()); ++p) {
      ImGui::PushID(p);
      const auto& pt = cable.points[p];
      char l[96];
      if (pt.position)
        std::snprintf(l, sizeof l, "point %d: %.1f, %.1f, %.1f mm", p, (*pt.position)[0] * 1e3, (*pt.position)[1] * 1e3,
                      (*pt.position)[2] * 1e3);
      else
        std::snprintf(l, sizeof l, "point %d: triangle %d", p, pt.triangle);
      if (tipped(ImGui::Selectable(l, selection.point == p, 0, ImVec2(190, 0)), "select this point (drag it in the viewport to slide it over the surface, Delete removes it)")) selection.point = p;
      ImGui::SameLine();
      if (tipped(ImGui::SmallButton("up"), "move this point one place earlier along the cable") && p > 0) {
        doc.edit("Reorder cable points", [&](RobotSpec& s) { std::swap(s.cables[c].points[p], s.cables[c].points[p - 1]); }, 0);
        selection.point = p - 1;
      }
      ImGui::SameLine();
      if (tipped(ImGui::SmallButton("down"), "move this point one place later along the cable") && p + 1 < static_cast<int>(cable.points.size())) {
        doc.edit("Reorder cable points", [&](RobotSpec& s) { std::swap(s.cables[c].points[p], s.cables[c].points[p + 1]); }, 0);
        selection.point = p + 1;
      }
      ImGui::SameLine();
      if (tipped(ImGui::SmallButton("x"), "delete this point (Ctrl+Z undoes)")) {
        doc.edit("Delete cable point", [&](RobotSpec& s) { s.cables[c].points.erase(s.cables[c].points.begin() + p); }, 0);
        selection.point = -1;
        ImGui::PopID();
        break;
      }
      ImGui::PopID();
    }
    if (tipped(ImGui::Button("Delete cable"), "remove this cable; motors that pulled it no longer do (Ctrl+Z undoes)")) {
      doc.edit("Delete cable", [&](RobotSpec& s) {
        s.cables.erase(s.cables.begin() + c);
        // motors refer to cables by index
        for (auto& m : s.motors) {
          m.cables.erase(std::remove(m.cables.begin(), m.cables.end(), c), m.cables.end());
          for (int& i : m.cables)
            if (i > c) --i;
        }
      }, 0);
      selection.cable = -1;
    }
  }
  end_panel();
}

}  // namespace sinew::ui
