// Motors: which cables each drives (one, or a tendon pair), spool radius, bounds
// on the contracted length, mirror partner.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <imgui.h>
#include <imgui_stdlib.h>

#include "mesh/surface_query.hpp"
#include "model/feet.hpp"
#include "spec/motor_defaults.hpp"
#include "ui/panels/panels.hpp"
#include "ui/widgets.hpp"

namespace sinew::ui {
namespace {

// a cable's length along its points on the body at rest [m] (0 without a mesh or points)
double rest_length(const Document& doc, int cable) {
  if (!doc.mesh() || cable < 0 || cable >= static_cast<int>(doc.spec().cables.size())) return 0;
  const auto& pts = doc.spec().cables[cable].points;
  const Eigen::VectorXd x = Eigen::Map<const Eigen::VectorXd>(doc.mesh()->tets.nodes.data(), doc.mesh()->tets.nodes.size());
  double L = 0;
  const int F = static_cast<int>(doc.mesh()->surface.rows());
  for (size_t i = 1; i < pts.size(); ++i)
    if (pts[i].triangle >= 0 && pts[i].triangle < F && pts[i - 1].triangle >= 0 && pts[i - 1].triangle < F)
      L += (surface_point_position(doc.mesh()->surface, pts[i].triangle, pts[i].barycentric, x) -
            surface_point_position(doc.mesh()->surface, pts[i - 1].triangle, pts[i - 1].barycentric, x)).norm();
  return L;
}

// a motor's cables in few characters: the motor's own name left out ("front_left_a" of motor
// "front_left" reads "~_a"), a tendon pair sharing a prefix as "~_a/b"
std::string cable_pair_text(std::vector<std::string> names, const std::string& motor) {
  for (auto& c : names)
    if (motor.size() >= 3 && c.size() > motor.size() && c.compare(0, motor.size(), motor) == 0) c.replace(0, motor.size(), 1, '~');
  if (names.size() != 2) return names.empty() ? std::string() : names[0];
  size_t common = 0;
  while (common < names[0].size() && common < names[1].size() && names[0][common] == names[1][common]) ++common;
  if (common >= 2) return names[0] + "/" + names[1].substr(common);
  return names[0] + " + " + names[1];
}

}  // namespace

void ShowMotorsPanel(bool* open, PanelColumn& column, Document& doc, Selection& selection, Probe& probe) {
  // the last panel of the left column: the rest of it down to the status bar
  if (!begin_column_panel(column, "Motors", open, 0, true)) return end_panel();
  const RobotSpec& spec = doc.spec();
  const int n = static_cast<int>(spec.motors.size());
  if (selection.motor >= n) selection.motor = -1;
  if (tipped(ImGui::Button("New motor"), "add a motor, then choose the cable it pulls (or two, a tendon pair) below")) {
    doc.edit("New motor", [&](RobotSpec& s) {
      MotorSpec m;
      m.name = std::string("motor") + std::to_string(n);
      if (selection.cable >= 0) m.cables = {selection.cable};
      // its range from the cable's length, as the paper's robots have it (spec/motor_defaults.hpp)
      if (const double L = rest_length(doc, selection.cable); L > 0) {
        const ContractionBounds b = contraction_bounds_for_cable(L);
        m.min_contraction = b.min;
        m.max_contraction = b.max;
      }
      s.motors.push_back(m);
      const double before = s.motor_mass.mass;
      // a new design's assembly: the paper's mass for one more motor, unless the designer set it
      // (an opened robot's is what its designer weighed, even where it equals the paper's)
      if (doc.new_design()) follow_motor_count(s, n);
      if (s.motor_mass.mass != before && s.motor_mass.nodes.empty() && doc.mesh()) {
        // on the highest nodes over the feet, not the highest of all (an animal's head)
        const auto& nodes = doc.mesh()->tets.nodes;
        const double height = nodes.col(1).maxCoeff() - nodes.col(1).minCoeff();
        s.motor_mass.nodes = assembly_nodes_over_feet(nodes, doc.mesh()->surface, std::max(s.motor_mass.top_band, 0.05 * height));
      }
    }, 0);
    selection.motor = n;
  }
  probe.item("motors.new");
  tip("adds a motor driving the selected cable, contracting it by up to half its length and letting out a tenth "
      "(the paper's robots' range); change the bounds below");
  if (n > 0) {
    ImGui::SameLine();
    ImGui::TextDisabled("%d motor%s", n, n == 1 ? "" : "s");
  }
  if (n == 0) {
    ImGui::TextWrapped("No motors yet. Select a cable above, then New motor: a motor winds one cable on its spool, "
                       "or two (a tendon pair).");
  } else {
    // one row a motor: what it pulls, its spool and its range, at a glance; a click selects it
    const float row = ImGui::GetTextLineHeightWithSpacing() + 2;
    // all of them at once (up to 8); with one selected, fewer rows leave room for its settings below
    const int rows = selection.motor >= 0 ? std::min(n, 4) : std::min(n, 8);
    const float height = row * static_cast<float>(rows + 1) + 4;
    // every column as wide as its widest text, so no name is cut off; a panel narrower
    // than the table scrolls it sideways
    auto cable_names = [&](const MotorSpec& motor) {
      std::vector<std::string> names;
      for (int c : motor.cables)
        if (c >= 0 && c < static_cast<int>(spec.cables.size())) names.push_back(spec.cables[c].name);
      return names;
    };
    auto range_text = [](const MotorSpec& motor) {
      char t[48];
      const bool small = std::max(std::abs(motor.min_contraction), std::abs(motor.max_contraction)) < 0.01;
      std::snprintf(t, sizeof t, small ? "%.1f..%.1f" : "%.0f..%.0f", motor.min_contraction * 1e3, motor.max_contraction * 1e3);
      return std::string(t);
    };
    float w_motor = ImGui::CalcTextSize("motor").x, w_pulls = ImGui::CalcTextSize("no cable").x;
    float w_range = ImGui::CalcTextSize("u [mm]").x;
    for (const MotorSpec& motor : spec.motors) {
      w_motor = std::max(w_motor, ImGui::CalcTextSize(motor.name.c_str()).x);
      w_pulls = std::max(w_pulls, ImGui::CalcTextSize(cable_pair_text(cable_names(motor), motor.name).c_str()).x);
      w_range = std::max(w_range, ImGui::CalcTextSize(range_text(motor).c_str()).x);
    }
    const ImGuiTableFlags flags = ImGuiTableFlags_RowBg | ImGuiTableFlags_BordersInnerV | ImGuiTableFlags_BordersOuterH |
                                  ImGuiTableFlags_SizingFixedFit | ImGuiTableFlags_ScrollX | ImGuiTableFlags_ScrollY;
    if (ImGui::BeginTable("motors", 4, flags, ImVec2(0, height + ImGui::GetStyle().ScrollbarSize))) {
      ImGui::TableSetupScrollFreeze(0, 1);
      ImGui::TableSetupColumn("motor", ImGuiTableColumnFlags_WidthFixed, w_motor);
      ImGui::TableSetupColumn("pulls", ImGuiTableColumnFlags_WidthFixed, w_pulls);
      ImGui::TableSetupColumn("r [mm]", ImGuiTableColumnFlags_WidthFixed, ImGui::CalcTextSize("r [mm]").x);
      ImGui::TableSetupColumn("u [mm]", ImGuiTableColumnFlags_WidthFixed, w_range);
      ImGui::TableHeadersRow();
      for (int m = 0; m < n; ++m) {
        const MotorSpec& motor = spec.motors[m];
        const std::vector<std::string> names = cable_names(motor);
        ImGui::TableNextRow();
        ImGui::TableNextColumn();
        const std::string label = motor.name + std::string("##motor") + std::to_string(m);
        if (ImGui::Selectable(label.c_str(), selection.motor == m, ImGuiSelectableFlags_SpanAllColumns)) selection.motor = m;
        if (selection.motor == m && ImGui::IsWindowAppearing()) ImGui::SetScrollHereY();
        probe.item(std::string("motors.item") + std::to_string(m));
        if (ImGui::IsItemHovered()) {
          std::string all = motor.name + " pulls ";
          for (size_t i = 0; i < names.size(); ++i) all += (i ? " and " : "") + names[i];
          if (names.empty()) all += "no cable yet";
          char more[160];
          std::snprintf(more, sizeof more, "\nspool radius %.2f mm, contraction %.1f .. %.1f mm%s%s", motor.spool_radius * 1e3,
                        motor.min_contraction * 1e3, motor.max_contraction * 1e3,
                        motor.mirror >= 0 && motor.mirror < n ? ", mirrors " : "",
                        motor.mirror >= 0 && motor.mirror < n ? spec.motors[motor.mirror].name.c_str() : "");
          ImGui::SetTooltip("%s%s\n(click to edit it below)", all.c_str(), more);
        }
        ImGui::TableNextColumn();
        if (names.empty()) ImGui::TextColored(ImVec4(1, 0.75f, 0.3f, 1), "no cable");
        else ImGui::TextUnformatted(cable_pair_text(names, motor.name).c_str());
        ImGui::TableNextColumn();
        ImGui::Text("%.1f", motor.spool_radius * 1e3);
        ImGui::TableNextColumn();
        ImGui::TextUnformatted(range_text(motor).c_str());
      }
      ImGui::EndTable();
    }
    if (selection.motor < 0) ImGui::TextDisabled("select a motor to edit it");
  }
  if (selection.motor >= 0) {
    const int m = selection.motor;
    const MotorSpec& motor = spec.motors[m];
    section("selected motor");
    std::string name = motor.name;
    if (tipped(ImGui::InputText("name##motor", &name), "the motor's name, used in result files and on the hardware panel")) doc.edit("Rename motor", [&](RobotSpec& s) { s.motors[m].name = name; });
    // one cable, or a tendon pair (two cables pulled by one spool)
    for (int slot = 0; slot < 2; ++slot) {
      const int current = slot < static_cast<int>(motor.cables.size()) ? motor.cables[slot] : -1;
      const std::string preview = current >= 0 && current < static_cast<int>(spec.cables.size()) ? spec.cables[current].name : std::string("none");
      const char* label = slot == 0 ? "cable" : "tendon pair";
      if (ImGui::BeginCombo(label, preview.c_str())) {
        if (slot == 1 && ImGui::Selectable("none", current < 0))
          doc.edit("Motor cables", [&](RobotSpec& s) { s.motors[m].cables.resize(std::min<size_t>(1, s.motors[m].cables.size())); }, 0);
        for (int c = 0; c < static_cast<int>(spec.cables.size()); ++c)
          if (ImGui::Selectable(spec.cables[c].name.c_str(), current == c))
            doc.edit("Motor cables", [&](RobotSpec& s) {
              auto& cs = s.motors[m].cables;
              if (static_cast<int>(cs.size()) <= slot) cs.resize(slot + 1, c);
              cs[slot] = c;
            }, 0);
        ImGui::EndCombo();
      }
      probe.item(std::string("motors.") + (slot == 0 ? "cable" : "pair"));
      tip(slot == 0 ? "the cable this motor's spool winds in" : "a second cable on the same spool (a tendon pair: both contract together)");
    }
    MotorSpec e = motor;
    if (edit_number("spool radius [mm]", e.spool_radius, 1e3, 0.5, 50.0, "%.2f", "u = r * theta: contraction per radian of the spool"))
      doc.edit("Spool radius", [&](RobotSpec& s) { s.motors[m].spool_radius = e.spool_radius; });
    if (edit_number("min contraction [mm]", e.min_contraction, 1e3, -100.0, 0.0, "%.1f", "lower bound on u (negative lets the cable out beyond its assembly length)"))
      doc.edit("Contraction bounds", [&](RobotSpec& s) { s.motors[m].min_contraction = e.min_contraction; });
    if (edit_number("max contraction [mm]", e.max_contraction, 1e3, 0.0, 200.0, "%.1f", "upper bound on u, the most cable the spool pulls in"))
      doc.edit("Contraction bounds", [&](RobotSpec& s) { s.motors[m].max_contraction = e.max_contraction; });
    const std::string mirror = motor.mirror >= 0 && motor.mirror < n ? spec.motors[motor.mirror].name : std::string("none");
    if (ImGui::BeginCombo("mirror partner", mirror.c_str())) {
      if (ImGui::Selectable("none", motor.mirror < 0)) doc.edit("Mirror partner", [&](RobotSpec& s) {
          if (s.motors[m].mirror >= 0 && s.motors[m].mirror < n) s.motors[s.motors[m].mirror].mirror = -1;
          s.motors[m].mirror = -1;
        }, 0);
      for (int o = 0; o < n; ++o)
        if (o != m && ImGui::Selectable(spec.motors[o].name.c_str(), motor.mirror == o))
          doc.edit("Mirror partner", [&](RobotSpec& s) {
            s.motors[m].mirror = o;
            s.motors[o].mirror = m;  // symmetry is mutual
          }, 0);
      ImGui::EndCombo();
    }
    tip("bilateral symmetry: in a symmetric gait this motor plays its partner's signal half a period later");
    if (tipped(ImGui::Button("Delete motor"), "remove this motor; its cables stay (Ctrl+Z undoes)")) {
      doc.edit("Delete motor", [&](RobotSpec& s) {
        s.motors.erase(s.motors.begin() + m);
        for (auto& o : s.motors) {
          if (o.mirror == m) o.mirror = -1;
          else if (o.mirror > m) --o.mirror;
        }
        if (doc.new_design()) follow_motor_count(s, n);
      }, 0);
      selection.motor = -1;
    }
  }
  end_panel();
}

}  // namespace sinew::ui
