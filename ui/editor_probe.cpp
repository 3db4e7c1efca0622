// The editor's state for GUI tests: what the probe writes each frame (ui/probe.hpp).
#include "ui/editor.hpp"

#include <algorithm>

namespace sinew::ui {

// what a GUI test needs to know
void Editor::write_probe_state() {
  auto& st = probe_.state();
  const Selection& sel = state_.selection;
  const auto& cables = doc_.spec().cables;
  const OptimizationSnapshot& snap = *optimization_.snapshot;
  const OptimizationSnapshot* shown = optimization_.shown();
  st["revision"] = doc_.revision();
  st["dirty"] = doc_.dirty();
  st["path"] = doc_.path();
  st["tool"] = to_string(state_.tool);
  st["cables"] = cables.size();
  st["selected_cable"] = sel.cable;
  st["selected_cable_points"] =
      sel.cable >= 0 && sel.cable < static_cast<int>(cables.size()) ? static_cast<int>(cables[sel.cable].points.size()) : 0;
  st["motors"] = doc_.spec().motors.size();
  st["has_result"] = shown && shown->result;
  st["screenshots"] = screenshots_;
  st["job"] = to_string(snap.state);
  st["job_message"] = snap.message;
  st["iterations"] = snap.iterations.empty() ? 0 : static_cast<int>(snap.iterations.size()) - 1;
  st["status"] = log_.status();
  st["status_error"] = log_.status_is_error();
  st["frame"] = state_.playback.frame;
  st["recovery_offered"] = offer_recovery_;
  st["dialog_open"] = dialog_.is_open();
  st["design_problem"] = compiler_.problem;
  st["meshing"] = meshing_.busy();
  st["has_mesh"] = doc_.mesh() != nullptr;
  st["nodes"] = doc_.mesh() ? static_cast<int>(doc_.mesh()->tets.nodes.rows()) : 0;
  st["tets"] = doc_.mesh() ? static_cast<int>(doc_.mesh()->tets.tets.rows()) : 0;
  st["imported"] = meshing_.imported.has_value() && !meshing_.imported_path.empty();
  if (meshing_.imported) {
    const Eigen::Vector3d size = meshing_.imported_report.bbox_max - meshing_.imported_report.bbox_min;
    st["imported_size"] = {size.x(), size.y(), size.z()};
    st["imported_scale"] = meshing_.placement.scale;
    st["imported_crossings"] = meshing_.imported_report.self_intersections;
    st["imported_closed"] = meshing_.imported_report.closed;
    st["repaired"] = meshing_.last_wrap.has_value();
    st["repairing"] = meshing_.repair_task.busy();
    st["scale_applied"] = meshing_.scale_applied();
  }
  st["tet_budget"] = meshing_.tet_options.max_nodes;
  // the Body panel's stand check: "" before one finished, else its verdict's word
  st["stand_busy"] = stand_.task.busy();
  st["stand_verdict"] = stand_.report ? stance_word(stand_.report->verdict) : "";
  st["stand_advice"] = stand_.report ? static_cast<int>(stand_.report->advice.size()) : 0;
  st["stand_stale"] = stand_.stale(doc_);
  st["markers"] = doc_.spec().markers.size();
  st["youngs_modulus"] = doc_.spec().material.youngs_modulus;
  st["selected_marker"] = sel.marker;
  st["tracking_markers"] = tracking_.data ? static_cast<int>(tracking_.data->markers.size()) : 0;
  st["tracking_mismatch"] = tracking_.mismatch;
  st["calibration"] = to_string(calibration_.snapshot->state);
  st["calibration_message"] = calibration_.snapshot->message;
  st["calibration_iterations"] = calibration_.snapshot->iterations.size();
  st["calibration_can_apply"] = calibration_.can_apply(doc_);
  if (shown && tracking_.data && !shown->model->markers.empty()) {
    const int k = std::clamp<int>(state_.playback.frame, 0, static_cast<int>(shown->best->states.size()) - 1);
    const MarkerComparison cmp = compare_markers(*shown->model, shown->best->states[k], k, tracking_.data.get());
    st["marker_rms"] = cmp.rms_m;
    st["markers_compared"] = cmp.compared;
  }
  // the shown motion: its speed, and how far the COM went along x
  if (shown && !shown->speeds.empty()) st["speed"] = shown->speeds.back();
  if (shown && shown->result) st["result_speed"] = shown->result->speed_body_lengths_per_min;
  if (shown && shown->best && shown->best->states.size() > 1) {
    const Eigen::Vector3d a = center_of_mass(*shown->model, shown->best->states.front()),
                          b = center_of_mass(*shown->model, shown->best->states.back());
    st["com_dx"] = b.x() - a.x();
    st["body_length"] = shown->model->body_length;
  }
  // what is shown: the stand check's settling, a run's (or an opened result's) motion, or none
  st["motion"] = optimization_.shows_settling() ? "settling" : shown ? "run" : "none";
  st["motion_frames"] = shown ? static_cast<int>(shown->best->states.size()) : 0;
  if (const ResultRecord* r = optimization_.verdict_result()) {
    const RunVerdict v = run_verdict(*r);
    st["verdict"] = v.headline;
    st["verdict_walks"] = v.walks;
  }
  st["stand"] = stand_.report ? stance_word(stand_.report->verdict) : "";
  st["saved_result"] = doc_.saved_result().record ? doc_.saved_result().path : "";
  st["saved_result_current"] = doc_.saved_result().current;
  st["new_design"] = doc_.new_design();
  st["assembly_mass"] = doc_.spec().motor_mass.mass;
  // co-design: the checkbox, the run, the cables it found and whether they wait for a decision;
  // the design's cable points at rest (by position where given, else where they bind) [m]
  st["optimize_cables"] = optimization_.optimize_cables;
  st["codesign_run"] = snap.codesign;
  st["design_pending"] = optimization_.design_pending(doc_);
  st["candidate_cables_shown"] = optimization_.candidate_cables(doc_) != nullptr;
  st["point_displacement_mm"] = snap.max_point_displacement * 1e3;
  st["can_undo"] = doc_.can_undo();
  st["undo_label"] = doc_.undo_label();
  {
    Json pts = Json::array();
    for (const auto& c : cables)
      for (const auto& p : c.points) {
        if (p.position) pts.push_back({(*p.position)[0], (*p.position)[1], (*p.position)[2]});
        else if (doc_.mesh() && p.triangle >= 0 && p.triangle < doc_.mesh()->surface.rows()) {
          const auto& N = doc_.mesh()->tets.nodes;
          const auto& F = doc_.mesh()->surface;
          Eigen::Vector3d q = Eigen::Vector3d::Zero();
          for (int a = 0; a < 3; ++a) q += p.barycentric[a] * N.row(F(p.triangle, a)).transpose();
          pts.push_back({q.x(), q.y(), q.z()});
        }
      }
    st["cable_points"] = pts;
  }
  const auto g = selected_gait(doc_, sel);
  st["gait"] = g.name;
  st["target_points"] = g.target.kind == TargetPath::Kind::kPolyline ? g.target.polyline.size() : 0;  // start included
  probe_.flush(now());
}

}  // namespace sinew::ui
