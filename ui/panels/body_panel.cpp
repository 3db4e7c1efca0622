// Body: import a surface, see its report, tetrahedralize it (on a worker, with
// cancel), see the tets.
#include <algorithm>

#include <imgui.h>

#include "ui/panels/panels.hpp"
#include "ui/widgets.hpp"

namespace sinew::ui {
namespace {

// does it stand: the check's verdict, its advice (tried) and the button that applies it
void ShowStandSection(const Document& doc, StandCheck& stand, Probe& probe) {
  section("stand");
  // a check that just finished is brought into view: its verdict and the button that applies
  // its advice come first, the long description after them (the column is short)
  if (stand.fresh) {
    ImGui::SetScrollHereY(0.0f);
    stand.fresh = false;
  }
  ImGui::BeginDisabled(stand.task.busy());
  if (ImGui::Button("Check stand")) stand.start(doc);
  ImGui::EndDisabled();
  probe.item("body.check_stand");
  tip("settle it with the motors off: does it stand, squash, tip, fall or slide?\nA design that does not stand gets changes\nthat were tried and made it stand.");
  const StandReport* r = stand.report ? &*stand.report : nullptr;
  if (r && !r->advice.empty()) {
    ImGui::SameLine();
    ImGui::BeginDisabled(stand.task.busy() || stand.stale(doc));
    if (ImGui::Button("Apply advice")) stand.apply_requested = true;
    ImGui::EndDisabled();
    probe.item("body.apply_stand_advice");
    tip("make the changes listed below to the design (one undo step) and check again");
  }
  if (stand.task.busy()) {
    ImGui::SameLine();
    ImGui::Text("settling ... %.1f s", stand.task.seconds());
    ImGui::SameLine();
    if (ImGui::SmallButton("cancel##stand")) stand.task.cancel();
  }
  if (!stand.error.empty()) ImGui::TextColored(ImVec4(1, 0.4f, 0.35f, 1), "%s", stand.error.c_str());
  if (!r) return;
  const bool stands = r->verdict == Stance::kStands;
  if (stand.stale(doc)) ImGui::TextDisabled("(the design changed since this check)");
  ImGui::PushTextWrapPos(0);
  ImGui::TextColored(stands ? ImVec4(0.55f, 0.9f, 0.55f, 1) : ImVec4(1, 0.7f, 0.35f, 1), "It %s", stance_word(r->verdict));
  if (!r->advice.empty()) {
    ImGui::TextUnformatted(r->advice_verified ? "Tried, and with it the robot stands:" : "Tried, but it still does not stand:");
    for (const StandAdvice& a : r->advice) {
      ImGui::Bullet();
      ImGui::TextWrapped("%s = %s: %s", a.field.c_str(), a.value.dump().c_str(), a.why.c_str());
    }
    if (!r->advice_verified) ImGui::TextWrapped("with it: %s", r->stance_after_advice.c_str());
  } else if (!stands) {
    ImGui::TextWrapped("No change of the robot file made it stand: change the body in your mesh tool (wider feet, a lower body).");
  }
  ImGui::TextDisabled("%s", ("It " + r->description).c_str());
  ImGui::PopTextWrapPos();
  if (ImGui::TreeNode("details##stand")) {
    ImGui::TextUnformatted(r->summary().c_str());
    ImGui::TreePop();
  }
}

}  // namespace

void ShowBodyPanel(bool* open, PanelColumn& column, const Document& doc, Meshing& meshing, StandCheck& stand, ViewOptions& view,
                   FileDialog& dialog, Probe& probe, Log& log) {
  // the first panel of the left column (widgets.hpp): while an import waits to be meshed its
  // scale and meshing settings come first and it takes most of the column; with a body it
  // is as tall as its counts and views
  const bool setting_up = meshing.imported && !doc.mesh();
  if (!begin_column_panel(column, "Body", open, setting_up ? column_room(column) - 40 : (stand.report ? 470 : 340))) return end_panel();
  if (ImGui::Button("Import mesh...")) {
    dialog.open(FileDialog::Mode::kOpen, FilePurpose::kImportMesh, "Import body mesh", {".obj", ".stl", ".ply", ".off"},
                design_folder(doc));
  }
  probe.item("body.import");
  tip("a closed triangle surface: OBJ, STL, PLY or OFF (or drop the file on the window)");
  ImGui::SameLine();
  {
    static const char* axes[] = {"y up", "z up", "x up", "-y up", "-z up", "-x up"};
    int a = static_cast<int>(meshing.up_axis);
    ImGui::SetNextItemWidth(70);
    if (ImGui::Combo("##up", &a, axes, 6)) meshing.up_axis = static_cast<UpAxis>(a);
    tip("which axis of the file points up (Sinew's up is +y); used by the next import");
    ImGui::SameLine();
    // the walking direction: the file axis turned to +x (the order of UpAxis after "file x")
    static const char* forward[] = {"x fwd", "y fwd", "z fwd", "-x fwd", "-y fwd", "-z fwd"};
    static const UpAxis forward_axis[] = {UpAxis::kX, UpAxis::kY, UpAxis::kZ, UpAxis::kNegX, UpAxis::kNegY, UpAxis::kNegZ};
    int fw = 0;
    for (int i = 0; i < 6; ++i)
      if (meshing.forward_axis && *meshing.forward_axis == forward_axis[i]) fw = i;
    ImGui::SetNextItemWidth(70);
    if (ImGui::Combo("##forward", &fw, forward, 6)) meshing.forward_axis = forward_axis[fw];
    tip("which axis of the file the robot walks along: the body is turned so it points along +x\n(body lengths and speeds are measured along it); used by the next import");
  }
  if (meshing.import_task.busy()) ImGui::Text("importing ... %.1f s", meshing.import_task.seconds());

  // with a body, the surface it was meshed from (its scale, meshing again) folds away
  bool show_source = true;
  if (meshing.imported && doc.mesh())
    show_source = ImGui::CollapsingHeader(meshing.scale_applied() ? "surface, scale and meshing###source"
                                                                   : "surface, scale and meshing (new scale)###source");
  if (meshing.imported && show_source) {
    const SurfaceReport& r = meshing.imported_report;
    section(meshing.imported_path.empty() ? "the body's surface" : "imported surface");
    if (!meshing.imported_path.empty()) ImGui::TextWrapped("%s", meshing.imported_path.c_str());
    ImGui::Text("%d vertices, %d triangles", r.vertices, r.triangles);
    auto problem = [](const char* what, int n) {
      if (n) ImGui::TextColored(ImVec4(1, 0.4f, 0.3f, 1), "%d %s (shown red)", n, what);
    };
    problem(r.self_intersections_capped ? "+ pairs of crossing triangles" : "pairs of crossing triangles",
            r.self_intersections);
    probe.item("body.crossings");
    problem("open edges (holes)", r.open_edges);
    problem("non-manifold edges", r.non_manifold_edges);
    problem("inconsistently oriented edges", r.inconsistent_edges);
    problem("zero-area triangles", r.degenerate_triangles);
    if (r.components > 1) ImGui::TextColored(ImVec4(1, 0.8f, 0.3f, 1), "%d separate parts", r.components);
    if (r.closed && !r.outward) ImGui::TextColored(ImVec4(1, 0.8f, 0.3f, 1), "inside out: it is flipped when meshed");
    if (!r.self_intersections_checked && r.triangles > 1)
      ImGui::TextDisabled("self-intersections not checked (too many candidate pairs)");
    // what TetGen cannot fill: offered as a repair into a solid (CGAL's alpha wrap, on a worker)
    const std::string left = needs_wrap(r);
    if (!left.empty()) {
      ImGui::TextWrapped("%s", r.closed ? "The surface crosses itself or is in several parts, so TetGen cannot fill it."
                                        : "This surface is not closed, so it has no inside to mesh.");
      ImGui::BeginDisabled(meshing.busy());
      if (tipped(ImGui::Button("Repair into a solid"),
                 "wrap it in one closed surface without crossings or holes (CGAL's alpha wrap, alpha = 1% of the size, "
                 "moved back inward by its offset): overlapping parts are joined, gaps narrower than alpha are closed "
                 "over; the shape error is measured and said"))
        meshing.start_repair(log);
      probe.item("body.repair");
      ImGui::EndDisabled();
    }
    if (meshing.repair_task.busy()) {
      ImGui::Text("repairing ... %.1f s", meshing.repair_task.seconds());
      ImGui::SameLine();
      if (tipped(ImGui::Button("Cancel##repair"), "stop the repair (the surface is unchanged)")) {
        meshing.repair_task.cancel();
        log.add("repair cancelled");
      }
    }
    if (meshing.last_wrap) {
      const WrapReport& w = *meshing.last_wrap;
      ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyleColorVec4(ImGuiCol_TextDisabled));
      ImGui::TextWrapped("repaired into a solid: %d -> %d vertices in %.1f s; shape error %.2f mm (%.2f%% of the size)%s",
                         w.vertices_before, w.vertices, w.seconds, 1000 * w.distance,
                         100 * w.distance / std::max(w.diagonal, 1e-300),
                         w.compensated ? "" : "; about the offset larger all round");
      ImGui::PopStyleColor();
      probe.item("body.repaired");
      tip(w.summary().c_str());
      if (tipped(ImGui::SmallButton("Undo repair"), "put the surface back as it was imported")) meshing.undo_repair();
    }

    // the scale: shown at once, applied to the body by Tetrahedralize
    section("scale");
    ImportScale& sc = meshing.scale;
    bool changed = false;
    int mode = static_cast<int>(sc.mode);
    changed |= ImGui::RadioButton("fit to length", &mode, 2);
    probe.item("body.scale.fit");
    tip("scale the surface so its longest horizontal side has this length (the shipped robots are 13-14 cm)");
    ImGui::SameLine();
    changed |= ImGui::RadioButton("units", &mode, 0);
    tip("the file's coordinates are in these units");
    ImGui::SameLine();
    changed |= ImGui::RadioButton("factor", &mode, 1);
    tip("metres per file unit, any number");
    sc.mode = static_cast<ImportScale::Mode>(mode);
    if (sc.mode == ImportScale::Mode::kFitLength) {
      changed |= edit_number("length [cm]", sc.fit_length, 100, 0.1, 1000.0, "%.2f",
                             "the body's longest horizontal extent after scaling");
      probe.item("body.scale.length");
    } else if (sc.mode == ImportScale::Mode::kUnits) {
      static const char* units[] = {"m", "cm", "mm", "inch"};
      static const double metres[] = {1.0, 0.01, 0.001, 0.0254};
      int u = 0;
      for (int i = 0; i < 4; ++i)
        if (sc.unit == metres[i]) u = i;
      ImGui::SetNextItemWidth(80);
      if (ImGui::Combo("file units", &u, units, 4)) sc.unit = metres[u], changed = true;
    } else {
      changed |= edit_number("metres per unit", sc.factor, 1.0, 1e-6, 1e3, "%.6g", "file coordinates times this are metres");
    }
    if (changed) meshing.apply_scale();
    const Eigen::Vector3d size = r.bbox_max - r.bbox_min;
    ImGui::TextWrapped("size %s x %s x %s", length_text(size.x()).c_str(), length_text(size.y()).c_str(),
                length_text(size.z()).c_str());
    ImGui::Text("volume %s (x %.4g per file unit)", volume_text(r.signed_volume).c_str(), meshing.placement.scale);
    if (doc.mesh() && !meshing.scale_applied())
      ImGui::TextColored(ImVec4(1, 0.8f, 0.3f, 1), "not applied yet: Tetrahedralize applies it");

    section("tetrahedralize");
    edit_int("node budget", meshing.tet_options.max_nodes, 0, 100000,
             "at most this many nodes (0: no budget). A finer surface is simplified and the tets coarsened to "
             "fit; 400-800 nodes (the shipped robots) optimize in minutes, 3,000 takes ten times as long a rollout");
    probe.item("body.budget");
    ImGui::Text("a rollout of %d nodes: about %.1f s", meshing.tet_options.max_nodes,
                estimated_rollout_seconds(meshing.tet_options.max_nodes, 168));
    edit_number("quality (radius/edge)", meshing.tet_options.max_radius_edge_ratio, 1.0, 1.1, 4.0, "%.3f",
                "TetGen -q: the largest allowed radius-edge ratio; smaller makes better shaped but more tets");
    edit_number("max tet volume [cm^3]", meshing.tet_options.max_volume, 1e6, 0.0, 100.0, "%.4f",
                "TetGen -a: 0 for no bound (with a node budget, one is chosen to fill it); smaller makes a finer mesh");
    ImGui::Checkbox("keep surface triangles", &meshing.tet_options.keep_surface);
    tip("TetGen -Y: do not split the input surface");
    ImGui::BeginDisabled(meshing.mesh_task.busy() || !r.closed);
    if (tipped(ImGui::Button("Tetrahedralize"), "fill the surface with tetrahedra at the scale above (TetGen, on a worker thread: the editor stays usable, Cancel stops it); cables and motor nodes move with the body")) meshing.start_tetrahedralize(log);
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
    const int nodes = static_cast<int>(b->tets.nodes.rows());
    ImGui::Text("%d nodes, %d tets, %d surface triangles", nodes, static_cast<int>(b->tets.tets.rows()),
                static_cast<int>(b->surface.rows()));
    probe.item("body.counts");
    const double rollout = estimated_rollout_seconds(nodes, 168);
    const ImVec4 cost_color = rollout > 10 ? ImVec4(1, 0.6f, 0.3f, 1) : ImGui::GetStyleColorVec4(ImGuiCol_Text);
    ImGui::TextColored(cost_color, "about %.1f s a rollout of 168 steps", rollout);
    tip("estimated for this machine kind (2 cores) from BENCHMARKS.md; an optimization runs 15-70 rollouts "
        "for gait discovery, then about two per iteration");
    ImGui::TextWrapped("size %s x %s x %s", length_text(size.x()).c_str(), length_text(size.y()).c_str(),
                       length_text(size.z()).c_str());
    ImGui::Text("volume %s", volume_text(b->quality.total_volume).c_str());
    // the tets' shape: slivers (tiny dihedral angles) make the elastic energy stiff and the solver slow
    const TetQuality& q = b->quality;
    const bool slivers = q.min_dihedral_deg < 5.0 || q.worst_radius_edge_ratio > 10.0;
    const ImVec4 quality_color = slivers ? ImVec4(1, 0.6f, 0.3f, 1) : ImGui::GetStyleColorVec4(ImGuiCol_Text);
    ImGui::TextColored(quality_color, "tet shape: dihedral angles %.1f .. %.1f deg,\nradius/edge ratio at most %.2f%s",
                       q.min_dihedral_deg, q.max_dihedral_deg, q.worst_radius_edge_ratio, slivers ? " (slivers)" : "");
    probe.item("body.quality");
    tip(slivers ? "some tets are slivers (nearly flat): they stiffen the simulation and slow it down; tetrahedralize "
                  "again (a smaller quality bound, or keep surface triangles)"
                : "the tets' shape: the smallest and largest angle between two faces of a tet, and the worst ratio of "
                  "circumradius to shortest edge (0.61 for a regular tet; under 2-3 is good)");
    if (!meshing.last_report.switches.empty() && meshing.meshed_source_id == meshing.source_id)
    {
      ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyleColorVec4(ImGuiCol_TextDisabled));
      ImGui::TextWrapped("%s", meshing.last_report.summary().c_str());
      ImGui::PopStyleColor();
      tip("how the mesh was made: the surface simplification and TetGen's switches");
    }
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
  if (doc.mesh()) ShowStandSection(doc, stand, probe);
  end_panel();
}

}  // namespace sinew::ui
