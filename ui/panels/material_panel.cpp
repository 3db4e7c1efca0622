// Material: elasticity, density, the motor assembly and the ground.
#include <imgui.h>

#include "ui/field_widgets.hpp"
#include "ui/panels/panels.hpp"
#include "ui/widgets.hpp"

namespace sinew::ui {

void ShowMaterialPanel(bool* open, PanelColumn& column, Document& doc, Tool& tool, const Model* design_model) {
  // folded until opened (its title bar in the left column), so that the cables and motors below get the room
  ImGui::SetNextWindowCollapsed(true, ImGuiCond_FirstUseEver);
  if (!begin_column_panel(column, "Material", open, 300)) return end_panel();
  // the fields as the robot file declares them (spec/robot_spec.hpp): label, unit, range, help
  for (const char* path : {"material.youngs_modulus", "material.poisson_ratio", "material.density", "material.damping"})
    edit_spec_field(doc, path);
  const RobotSpec& s = doc.spec();
  section("motor assembly");
  edit_spec_field(doc, "motor_mass.mass");
  if (s.motor_mass.nodes.empty()) {
    edit_spec_field(doc, "motor_mass.top_band");
  } else {
    ImGui::Text("%d selected nodes carry it", static_cast<int>(s.motor_mass.nodes.size()));
    ImGui::SameLine();
    if (tipped(ImGui::SmallButton("use top band"), "carry the motor assembly on the nodes of the top band again, instead of the selected nodes"))
      doc.edit("Motor nodes: top band", [](RobotSpec& d) { d.motor_mass.nodes.clear(); }, 0);
  }
  if (ImGui::RadioButton("box-select nodes (B)", tool == Tool::kSelectNodes)) tool = tool == Tool::kSelectNodes ? Tool::kNavigate : Tool::kSelectNodes;
  tip("drag a rectangle in the viewport: the nodes inside carry the motor assembly (Shift adds to the selection)");
  if (design_model) ImGui::TextDisabled("%d carrying nodes, total mass %.1f g", static_cast<int>(design_model->motor_nodes.size()),
                                         design_model->total_mass() * 1e3);
  section("ground");
  edit_spec_field(doc, "ground.friction_model");
  if (doc.spec().ground.friction_model == FrictionModel::kCoulomb) {
    edit_spec_field(doc, "ground.coulomb_friction");
    edit_spec_field(doc, "ground.coulomb_slip_speed");
  } else {
    edit_spec_field(doc, "ground.friction");
  }
  ImGui::TextDisabled("every field of the file: View > All fields");
  end_panel();
}

}  // namespace sinew::ui
