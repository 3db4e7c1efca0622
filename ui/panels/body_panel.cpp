// Body: import a surface, see its report, tetrahedralize it (on a worker, with
// cancel), see the tets. Material: elasticity, density, the motor assembly and
// the ground.
#include <imgui.h>

#include "ui/panels/panels.hpp"
#include "ui/widgets.hpp"

namespace sinew::ui {

void ShowBodyPanel(bool* open, const Document& doc, Meshing& meshing, ViewOptions& view, FileDialog& dialog,
                   Probe& probe, Log& log) {
  if (!begin_panel("Body", open, 0, 20, 330, 250)) return end_panel();
  if (ImGui::Button("Import mesh...")) {
    dialog.open(FileDialog::Mode::kOpen, FilePurpose::kImportMesh, "Import body mesh", {".obj", ".stl", ".ply", ".off"}, "");
  }
  probe.item("body.import");
  tip("a closed triangle surface: OBJ, STL, PLY or OFF (or drop the file on the window)");
  ImGui::SameLine();
  {
    static const char* units[] = {"m", "cm", "mm"};
    static const double scales[] = {1.0, 0.01, 0.001};
    int u = meshing.import_options.unit_scale == 0.01 ? 1 : meshing.import_options.unit_scale == 0.001 ? 2 : 0;
    ImGui::SetNextItemWidth(60);
    if (ImGui::Combo("units", &u, units, 3)) meshing.import_options.unit_scale = scales[u];
    tip("the unit of the file's coordinates");
    ImGui::SameLine();
    static const char* axes[] = {"y up", "z up", "x up"};
    int a = static_cast<int>(meshing.import_options.up_axis);
    ImGui::SetNextItemWidth(70);
    if (ImGui::Combo("##up", &a, axes, 3)) meshing.import_options.up_axis = static_cast<UpAxis>(a);
    tip("which axis of the file points up (Sinew's up is +y)");
  }
  if (meshing.import_task.busy()) ImGui::Text("importing ... %.1f s", meshing.import_task.seconds());

  if (meshing.imported) {
    const SurfaceReport& r = meshing.imported_report;
    section("imported surface");
    ImGui::TextWrapped("%s", meshing.imported_path.c_str());
    ImGui::Text("%d vertices, %d triangles, volume %.1f cm^3", r.vertices, r.triangles, r.signed_volume * 1e6);
    const Eigen::Vector3d size = r.bbox_max - r.bbox_min;
    ImGui::Text("size %.1f x %.1f x %.1f cm", size.x() * 100, size.y() * 100, size.z() * 100);
    auto problem = [](const char* what, int n) {
      if (n) ImGui::TextColored(ImVec4(1, 0.4f, 0.3f, 1), "%d %s (shown red)", n, what);
    };
    problem("open edges", r.open_edges);
    problem("non-manifold edges", r.non_manifold_edges);
    problem("inconsistently oriented edges", r.inconsistent_edges);
    problem("zero-area triangles", r.degenerate_triangles);
    if (r.closed && !r.outward) ImGui::TextColored(ImVec4(1, 0.8f, 0.3f, 1), "inside out: it is flipped when meshed");
    if (!r.closed) ImGui::TextWrapped("This surface is not closed, so it has no inside to mesh. Repair it in a mesh tool (close the holes) and import it again.");

    section("tetrahedralize");
    edit_number("quality (radius/edge)", meshing.tet_options.max_radius_edge_ratio, 1.0, 1.1, 4.0, "%.3f",
                "TetGen -q: the largest allowed radius-edge ratio; smaller makes better shaped but more tets");
    edit_number("max tet volume [cm^3]", meshing.tet_options.max_volume, 1e6, 0.0, 100.0, "%.4f",
                "TetGen -a: 0 for no bound; smaller makes a finer mesh (slower simulation)");
    ImGui::Checkbox("keep surface triangles", &meshing.tet_options.keep_surface);
    tip("TetGen -Y: do not split the input surface");
    ImGui::BeginDisabled(meshing.mesh_task.busy() || !r.closed);
    if (tipped(ImGui::Button("Tetrahedralize"), "fill the surface with tetrahedra (TetGen, on a worker thread: the editor stays usable, Cancel stops it)")) meshing.start_tetrahedralize(log);
    probe.item("body.tetrahedralize");
    ImGui::EndDisabled();
  }
  if (meshing.mesh_task.busy()) {
    ImGui::Text("meshing ... %.1f s", meshing.mesh_task.seconds());
    ImGui::SameLine();
    if (tipped(ImGui::Button("Cancel##mesh"), "stop meshing now (the TetGen process is killed; the design is unchanged)")) {
      meshing.mesh_task.cancel();
      log.add("meshing cancelled");
    }
  }

  if (const auto& b = doc.mesh()) {
    section("body");
    const Eigen::Vector3d size = b->tets.nodes.colwise().maxCoeff() - b->tets.nodes.colwise().minCoeff();
    ImGui::Text("%d nodes, %d tets, %d surface triangles", static_cast<int>(b->tets.nodes.rows()),
                static_cast<int>(b->tets.tets.rows()), static_cast<int>(b->surface.rows()));
    ImGui::Text("size %.1f x %.1f x %.1f cm, volume %.1f cm^3", size.x() * 100, size.y() * 100, size.z() * 100,
                b->quality.total_volume * 1e6);
    ImGui::Text("dihedral angles %.1f .. %.1f deg", b->quality.min_dihedral_deg, b->quality.max_dihedral_deg);
    if (b->quality.inverted_or_flat) ImGui::TextColored(ImVec4(1, 0.4f, 0.3f, 1), "%d flat or inverted tets", b->quality.inverted_or_flat);
    ImGui::Checkbox("wireframe", &view.show_tets);
    tip("draw every tet's edges");
    ImGui::SameLine();
    ImGui::Checkbox("cut-away", &view.show_cut);
    tip("show only the tets on the near side of a cut through the body's width");
    if (view.show_cut) {
      float c = static_cast<float>(view.cut_height);
      if (tipped(ImGui::SliderFloat("cut", &c, 0.0f, 1.0f), "where the cut-away plane crosses the body's width (0: nothing shown, 1: all of it)")) view.cut_height = c;
    }
  } else if (!meshing.imported) {
    ImGui::TextWrapped("No body yet: import a closed surface mesh.");
  }
  end_panel();
}

void ShowMaterialPanel(bool* open, Document& doc, Tool& tool, const Model* design_model) {
  if (!begin_panel("Material", open, 0, 272, 330, 215)) return end_panel();
  RobotSpec s = doc.spec();
  if (edit_number("Young's modulus [kPa]", s.material.youngs_modulus, 1e-3, 1.0, 10000.0, "%.1f",
                  "stiffness of the body material; the paper's foam is about 30 kPa"))
    doc.edit("Young's modulus", [&](RobotSpec& d) { d.material.youngs_modulus = s.material.youngs_modulus; });
  if (edit_number("Poisson ratio", s.material.poisson_ratio, 1.0, 0.0, 0.49, "%.3f",
                  "compressibility: 0 compresses freely, 0.49 is nearly incompressible (slower to simulate)"))
    doc.edit("Poisson ratio", [&](RobotSpec& d) { d.material.poisson_ratio = s.material.poisson_ratio; });
  if (edit_number("density [kg/m^3]", s.material.density, 1.0, 1.0, 3000.0, "%.1f", "mass per volume of the body"))
    doc.edit("Density", [&](RobotSpec& d) { d.material.density = s.material.density; });
  section("motor assembly");
  if (edit_number("mass [g]", s.motor_mass.mass, 1e3, 0.0, 2000.0, "%.1f",
                  "motors, controllers and battery: spread evenly over the carrying nodes"))
    doc.edit("Motor mass", [&](RobotSpec& d) { d.motor_mass.mass = s.motor_mass.mass; });
  if (s.motor_mass.nodes.empty()) {
    if (edit_number("top band [mm]", s.motor_mass.top_band, 1e3, 0.0, 100.0, "%.1f",
                    "every node within this distance below the highest node carries the assembly"))
      doc.edit("Motor band", [&](RobotSpec& d) { d.motor_mass.top_band = s.motor_mass.top_band; });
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
  if (edit_number("friction [1/m]", s.ground.friction, 1.0, 0.0, 1e5, "%.0f",
                  "tangential penalty mu: energy mu * N_prev * |dx_t|^2 (0 is frictionless)"))
    doc.edit("Friction", [&](RobotSpec& d) { d.ground.friction = s.ground.friction; });
  end_panel();
}

}  // namespace sinew::ui
